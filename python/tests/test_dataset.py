"""Datasets: `boxgrasp merge`'s NPZ as numpy reads it, and `boxgrasp.ray` giving the labels of
`boxgrasp batch` on a local Ray (skipped, saying why, where Ray is not installed)."""

import json
import os
import subprocess

import numpy as np
import pytest

# Quick trials: one box, one pose, judged at the end of closing.
FLAGS = ["--boxes", "1", "--per-box", "1", "--success-criterion", "authors,release"]


def _batch(cli, manifest, out, *extra):
    done = subprocess.run(
        [str(cli), "batch", str(manifest), "--out", str(out), *FLAGS, "--progress", "none", *extra],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    merged = subprocess.run([str(cli), "merge", str(out)], capture_output=True, text=True)
    assert merged.returncode == 0, merged.stderr


def test_the_merged_npz_is_what_numpy_loads_and_matches_the_json_lines(cli, tmp_path):
    manifest = tmp_path / "objects.txt"
    manifest.write_text("builtin:box\nbuiltin:mug\n")
    _batch(cli, manifest, tmp_path / "out")
    data = np.load(tmp_path / "out" / "grasps.npz")
    assert sorted(data.files) == sorted(
        ["transforms", "object_index", "grasp_id", "box_id", "objects", "success_authors",
         "invalid_authors", "success_release", "invalid_release"]
    )
    m = len(data["object_index"])
    assert m == 2
    assert data["transforms"].shape == (m, 4, 4) and data["transforms"].dtype == np.float64
    assert np.allclose(data["transforms"][:, 3, :], [0, 0, 0, 1])
    rotations = data["transforms"][:, :3, :3]
    assert np.allclose(rotations @ rotations.transpose(0, 2, 1), np.eye(3), atol=1e-9)
    assert list(data["objects"]) == ["builtin_box", "builtin_mug"]
    assert data["object_index"].dtype == np.int64 and data["success_authors"].dtype == bool
    lines = [json.loads(line) for line in (tmp_path / "out" / "grasps.jsonl").read_text().splitlines()]
    assert len(lines) == m
    for i, line in enumerate(lines):
        assert np.array_equal(data["transforms"][i], np.array(line["transform"]))
        assert data["objects"][data["object_index"][i]] == line["object"]
        assert data["success_release"][i] == line["success"]["release"]


def test_ray_tasks_give_the_labels_of_the_command_line(cli, tmp_path):
    try:
        import ray
    except ImportError as e:
        # CI installs Ray (the README's optional line) and sets this, so a broken install fails.
        if os.environ.get("BOXGRASP_REQUIRE_RAY"):
            raise
        pytest.skip(f"ray is not installed ({e}); `pip install ray` to run this test")
    import boxgrasp.ray

    manifest = tmp_path / "objects.txt"
    manifest.write_text("builtin:box\nbuiltin:bowl\nmissing.stl\n")
    reference = tmp_path / "cli"
    done = subprocess.run(
        [str(cli), "batch", str(manifest), "--out", str(reference), *FLAGS, "--progress", "none"],
        capture_output=True, text=True,
    )
    assert done.returncode == 4, done.stderr  # the missing file: recorded, the others written
    subprocess.run([str(cli), "merge", str(reference)], capture_output=True)
    ray.init(num_cpus=2, include_dashboard=False)
    try:
        out = tmp_path / "ray"
        counts = boxgrasp.ray.batch(str(manifest), str(out), FLAGS, cli=str(cli))
        assert counts == {"done": 2, "skipped": 0, "failed": 1}
        # Resumed: every object complete is skipped; the failed one is tried again.
        counts = boxgrasp.ray.batch(str(manifest), str(out), FLAGS, cli=str(cli))
        assert counts == {"done": 0, "skipped": 2, "failed": 1}
        with pytest.raises(ValueError, match="other parameters"):
            boxgrasp.ray.batch(str(manifest), str(out), ["--per-box", "2"], cli=str(cli))
    finally:
        ray.shutdown()
    boxgrasp.ray.merge(str(out), cli=str(cli))
    for name in ["grasps.jsonl", "grasps.npz"]:
        assert (out / name).read_bytes() == (reference / name).read_bytes(), name
