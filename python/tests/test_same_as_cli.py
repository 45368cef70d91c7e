"""The Python package plans exactly what the command line plans."""

import json
import subprocess

import numpy as np

import boxgrasp


def test_a_plan_from_python_has_the_clis_poses(cli, tmp_path):
    out = tmp_path / "mug.json"
    subprocess.run(
        [str(cli), "plan", "builtin:mug", "--seed", "7", "--per-box", "10", "--out", str(out)],
        check=True,
        capture_output=True,
    )
    grasps = json.loads(out.read_text())["grasps"]
    plan = boxgrasp.plan(boxgrasp.load("builtin:mug"), seed=7, per_box=10)
    assert len(plan) == len(grasps) > 0
    np.testing.assert_allclose(plan.positions, [g["position"] for g in grasps], rtol=0, atol=1e-12)
    np.testing.assert_allclose(plan.quat_xyzw, [g["quat_xyzw"] for g in grasps], rtol=0, atol=1e-12)
    np.testing.assert_allclose(plan.object_from_hand, [g["transform"] for g in grasps], atol=1e-12)
    np.testing.assert_array_equal(plan.box_ids, [g["box_id"] for g in grasps])
    np.testing.assert_allclose(plan.x_t, [g["x_t_m"] for g in grasps], rtol=0, atol=1e-12)
    np.testing.assert_allclose(plan.alpha_t, [g["alpha_t_rad"] for g in grasps], rtol=0, atol=1e-12)
    # And the file Python writes is the command line's, apart from nothing.
    assert json.loads(plan.to_json())["grasps"] == grasps


def test_another_seed_gives_other_poses():
    mug = boxgrasp.load("builtin:mug")
    a, b = boxgrasp.plan(mug, seed=1, per_box=5), boxgrasp.plan(mug, seed=2, per_box=5)
    assert a.positions.shape == b.positions.shape
    assert not np.allclose(a.positions, b.positions)
