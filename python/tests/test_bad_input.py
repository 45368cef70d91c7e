"""Bad input is a Python exception with a clear message, never a crash."""

import numpy as np
import pytest

import boxgrasp


def test_nan_points_raise_naming_the_row(box_points):
    bad = box_points.copy()
    bad[3, 1] = np.nan
    bad[9, 0] = np.inf
    with pytest.raises(ValueError, match=r"2 rows with NaN or infinite values \(the first is row 3\)"):
        boxgrasp.Object.from_points(bad)
    dropped = boxgrasp.Object.from_points(bad, up="z", drop_non_finite=True)
    assert len(dropped) == len(box_points) - 2
    assert any("dropped 2 of" in w for w in dropped.warnings)


def test_all_nan_with_drop_gives_the_readers_message():
    with pytest.raises(ValueError, match="no finite points"):
        boxgrasp.Object.from_points(np.full((5, 3), np.nan), drop_non_finite=True)


@pytest.mark.parametrize(
    "points, error, message",
    [
        (np.zeros((4, 2)), ValueError, r"shape \(N, 3\), not \[4, 2\]"),
        (np.zeros(12), ValueError, r"shape \(N, 3\), not \[12\]"),
        (np.zeros((0, 3)), ValueError, "is empty"),
        (np.zeros((4, 3), dtype=np.int64), TypeError, "float32 or float64, not int64"),
        (np.zeros((6, 4))[:, :3], ValueError, "not C-contiguous"),
        (np.zeros((3, 6)).T, ValueError, "not C-contiguous"),
        ([[0.0, 0.0, 0.0]] * 4, TypeError, "must be a numpy array"),
        (np.zeros((10, 3)), ValueError, "only 1 distinct point"),
        (np.outer(np.arange(10.0), [0.01, 0, 0]), ValueError, "lie on one line"),
    ],
)
def test_bad_arrays_raise(points, error, message):
    with pytest.raises(error, match=message):
        boxgrasp.Object.from_points(points)


def test_a_triangle_past_the_vertices_raises():
    vertices = np.array([[0, 0, 0], [0.1, 0, 0], [0, 0.1, 0], [0, 0, 0.1]])
    with pytest.raises(ValueError, match="vertex 7"):
        boxgrasp.Object.from_mesh(vertices, np.array([[0, 1, 7]]))
    with pytest.raises(ValueError, match="not a vertex index"):
        boxgrasp.Object.from_mesh(vertices, np.array([[0, 1, -1]]))
    with pytest.raises(TypeError, match="int32, int64"):
        boxgrasp.Object.from_mesh(vertices, np.array([[0.0, 1.0, 2.0]]))


def test_an_unknown_hand_raises_listing_the_presets():
    with pytest.raises(ValueError, match="unknown hand; the built-in hands are softhand-paper"):
        boxgrasp.plan(boxgrasp.load("builtin:box"), hand="robotiq")


def test_bad_keywords_and_values_raise():
    box = boxgrasp.load("builtin:box")
    with pytest.raises(TypeError, match="unexpected keyword argument 'per_boxes'"):
        boxgrasp.plan(box, per_boxes=3)
    with pytest.raises(ValueError, match="fit=\"round\""):
        boxgrasp.decompose(box, fit="round")
    with pytest.raises(ValueError, match="invalid parameter boxes"):
        boxgrasp.plan(box, boxes=0)
    with pytest.raises(TypeError, match="per_box must be a non-negative integer, not many"):
        boxgrasp.plan(box, per_box="many")
    with pytest.raises(ValueError, match="units=\"cm\""):
        boxgrasp.Object.from_points(np.eye(3, 3), units="cm")
    with pytest.raises(ValueError, match="not an up axis"):
        boxgrasp.load("builtin:box", up="sideways")


def test_missing_files_and_other_objects_raise():
    with pytest.raises(FileNotFoundError, match="no such file"):
        boxgrasp.load("/nonexistent/cup.ply")
    box, mug = boxgrasp.load("builtin:box"), boxgrasp.load("builtin:mug")
    plan = boxgrasp.plan(box, boxes=1, per_box=1)
    with pytest.raises(ValueError, match="another object"):
        boxgrasp.simulate(mug, plan)
    with pytest.raises(ValueError, match="grip"):
        boxgrasp.simulate(box, plan, criteria="grip")
