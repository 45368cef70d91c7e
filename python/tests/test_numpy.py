"""numpy in, numpy out: shapes, dtypes, frames and a round trip."""

import json

import numpy as np
import pytest

import boxgrasp


def test_points_round_trip_through_an_object(box_points):
    obj = boxgrasp.Object.from_points(box_points, up="z")
    assert obj.points.dtype == np.float64
    np.testing.assert_array_equal(obj.points, box_points)
    np.testing.assert_array_equal(obj.up, [0.0, 0.0, 1.0])
    assert obj.support_height_m == 0.0
    assert obj.source == "<points>" and len(obj) == len(box_points)
    assert obj.triangles is None


def test_float32_millimetres_become_float64_metres(box_points):
    obj = boxgrasp.Object.from_points((box_points * 1000).astype(np.float32), up="z", units="mm")
    np.testing.assert_allclose(obj.points, box_points, atol=1e-9)


def test_auto_up_finds_the_base_of_a_tilted_box(box_points):
    # The box turned a quarter turn about x: its base now faces -y... or +y; either way its
    # largest face, not the z axis it had.
    turned = box_points[:, [0, 2, 1]].copy()
    obj = boxgrasp.Object.from_points(turned)
    assert abs(abs(obj.up[1]) - 1.0) < 1e-9, obj.up


def test_a_mesh_round_trips_its_triangles():
    mug = boxgrasp.load("builtin:mug", up="z")
    again = boxgrasp.Object.from_mesh(mug.points, mug.triangles.astype(np.int64), up="z")
    np.testing.assert_array_equal(again.triangles, mug.triangles)
    assert again.fingerprint == mug.fingerprint


def test_boxes_and_labels_cover_the_points(box_points):
    obj = boxgrasp.Object.from_points(box_points, up="z")
    boxes = boxgrasp.decompose(obj)
    k = len(boxes)
    assert boxes.centers.shape == (k, 3) and boxes.half_extents.shape == (k, 3)
    assert boxes.rotations.shape == (k, 3, 3)
    for r in boxes.rotations:
        np.testing.assert_allclose(r.T @ r, np.eye(3), atol=1e-9)
        assert np.linalg.det(r) == pytest.approx(1.0)
    assert boxes.labels.shape == (len(box_points),)
    assert set(boxes.labels) <= set(range(k))
    # Every point lies inside its box.
    for i, p in enumerate(box_points):
        b = boxes.labels[i]
        local = boxes.rotations[b].T @ (p - boxes.centers[b])
        assert np.all(np.abs(local) <= boxes.half_extents[b] + 1e-9)


def test_split_criterion_is_the_keyword_and_criterion_its_deprecated_name(box_points):
    obj = boxgrasp.Object.from_points(box_points, up="z")
    area = boxgrasp.decompose(obj, split_criterion="area")
    with pytest.warns(DeprecationWarning, match="split_criterion"):
        old = boxgrasp.decompose(obj, criterion="area")
    np.testing.assert_array_equal(area.centers, old.centers)
    with pytest.raises(TypeError, match="old name"):
        boxgrasp.decompose(obj, split_criterion="area", criterion="area")
    with pytest.raises(ValueError, match="split_criterion"):
        boxgrasp.decompose(obj, split_criterion="weight")


def test_plan_arrays_agree_with_each_other_and_the_file(box_points):
    obj = boxgrasp.Object.from_points(box_points, up="z")
    plan = boxgrasp.plan(obj, seed=3, boxes=1, per_box=8)
    m = len(plan)
    assert plan.object_from_hand.shape == (m, 4, 4) and plan.quat_xyzw.shape == (m, 4)
    np.testing.assert_allclose(plan.object_from_hand[:, :3, 3], plan.positions)
    np.testing.assert_allclose(np.linalg.norm(plan.quat_xyzw, axis=1), 1.0)
    # The rotation of each matrix is its quaternion's.
    x, y, z, w = plan.quat_xyzw.T
    first_column = np.column_stack([1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w)])
    np.testing.assert_allclose(plan.object_from_hand[:, :3, 0], first_column, atol=1e-12)
    assert np.all(plan.box_ids == 0)
    assert np.all(np.abs(plan.alpha_t) <= np.radians(40) + 1e-12)
    assert sum(plan.rejections.values()) + m >= plan.poses_wanted
    grasps = json.loads(plan.to_json())["grasps"]
    np.testing.assert_array_equal([g["position"] for g in grasps], plan.positions)


def test_the_surface_baseline_has_no_boxes():
    plan = boxgrasp.plan(boxgrasp.load("builtin:box"), method="surface")
    assert plan.method == "surface" and np.all(plan.box_ids == -1)


def test_hands_and_builtins_are_listed():
    assert "softhand-paper" in boxgrasp.hands()
    assert "mug" in boxgrasp.builtins()


def test_simulate_judges_every_pose_with_progress():
    box = boxgrasp.load("builtin:box")
    plan = boxgrasp.plan(box, boxes=1, per_box=2)
    calls = []
    sim = boxgrasp.simulate(box, plan, criteria="authors", progress=lambda d, t: calls.append((d, t)))
    assert len(sim) == 2 and sim.criteria == ["authors"]
    assert set(sim.outcomes("authors")) <= {"success", "failure", "invalid"}
    assert sim.success("authors").dtype == np.bool_
    assert sim.success_rate("authors") == np.mean(sim.success("authors"))
    assert sim.body == "mesh" and sim.object_mass_kg > 0
    assert len(sim.trials()) == 2 and "criteria" in sim.trials()[0]
    assert all(t == 2 for _, t in calls)
    with pytest.raises(ValueError, match="not judged"):
        sim.success("lift")


def test_an_exception_in_progress_stops_the_trials():
    box = boxgrasp.load("builtin:box")
    plan = boxgrasp.plan(box, boxes=1, per_box=40)

    def stop(done, total):
        raise RuntimeError(f"stopped at {done} of {total}")

    # The first progress call (after about 50 ms) raises: the trials not yet started are
    # skipped and the exception comes out of simulate.
    with pytest.raises(RuntimeError, match="stopped at .* of 40"):
        boxgrasp.simulate(box, plan, criteria="authors", progress=stop)
