"""Label a dataset on a Ray cluster: one Ray task per object, each running the command line's
``boxgrasp batch MANIFEST --out DIR --object ID`` on a folder every node sees, so that the
outputs (``DIR/objects/ID/``), the resume (complete objects skipped, their inputs checked) and
the labels are exactly those of ``boxgrasp batch`` on Slurm, Kubernetes or one machine.

    import ray, boxgrasp.ray
    ray.init()                                     # or ray.init(address="auto") on a cluster
    report = boxgrasp.ray.batch("manifest.txt", "dataset", flags=["--per-box", "40"])
    boxgrasp.ray.merge("dataset")                  # Table I, grasps.jsonl, grasps.npz

Needs ``ray`` (``pip install ray``) and the ``boxgrasp`` binary on every node (``cli=`` gives
its path; default: ``$BOXGRASP_CLI``, else ``boxgrasp`` on the PATH).
"""

from __future__ import annotations

import json
import os
import subprocess
from typing import Dict, List, Optional, Sequence

# Exit code of `boxgrasp batch` when the object failed (recorded in its error.json).
SOME_FAILED = 4


def _cli(cli: Optional[str]) -> str:
    return cli or os.environ.get("BOXGRASP_CLI", "boxgrasp")


def object_ids(
    manifest: str, out: str, flags: Sequence[str] = (), cli: Optional[str] = None
) -> List[str]:
    """The IDs of the manifest's objects (a manifest file or a glob), in its order, as
    ``boxgrasp batch --list-objects`` gives them."""
    done = subprocess.run(
        [_cli(cli), "batch", manifest, "--out", out, *flags, "--list-objects"],
        capture_output=True,
        text=True,
    )
    if done.returncode != 0:
        raise ValueError(done.stderr.strip() or f"boxgrasp batch exited {done.returncode}")
    return done.stdout.split()


def _label(manifest: str, out: str, flags: Sequence[str], cli: str, object_id: str) -> Dict:
    """One object: the JSON line `boxgrasp batch --progress json` prints for it."""
    done = subprocess.run(
        [cli, "batch", manifest, "--out", out, *flags, "--object", object_id,
         "--threads", "1", "--progress", "json"],
        capture_output=True,
        text=True,
    )
    lines = [json.loads(line) for line in done.stdout.splitlines() if line.startswith("{")]
    if done.returncode not in (0, SOME_FAILED) or not lines:
        return {"id": object_id, "status": "failed",
                "error": done.stderr.strip() or f"boxgrasp batch exited {done.returncode}"}
    return lines[-1]


def batch(
    manifest: str,
    out: str,
    flags: Sequence[str] = (),
    cli: Optional[str] = None,
    num_cpus: float = 1,
) -> Dict[str, int]:
    """Map the manifest's objects over the Ray cluster, one task (of ``num_cpus`` CPUs) per
    object, into the folder ``out``. ``flags`` are ``boxgrasp batch``'s (``["--per-box",
    "40", "--seed", "0"]``; not ``--out``, ``--object``, ``--progress`` or the shard flags).
    Returns the counts of objects ``done``, ``skipped`` (complete from an earlier run) and
    ``failed`` (each in ``out/objects/ID/error.json``). Raises ``ValueError`` for a bad
    manifest or flag, before any task starts."""
    import ray

    cli = _cli(cli)
    flags = list(flags)
    ids = object_ids(manifest, out, flags, cli)
    task = ray.remote(num_cpus=num_cpus)(_label)
    lines = ray.get([task.remote(manifest, out, flags, cli, i) for i in ids])
    counts = {"done": 0, "skipped": 0, "failed": 0}
    for line in lines:
        counts[line.get("status", "failed")] = counts.get(line.get("status", "failed"), 0) + 1
    return counts


def merge(out: str, cli: Optional[str] = None) -> str:
    """``boxgrasp merge out``: Table I and the dataset files; returns what it printed. Raises
    ``RuntimeError`` when it failed (objects left out are not a failure: they are listed)."""
    done = subprocess.run([_cli(cli), "merge", out], capture_output=True, text=True)
    if done.returncode not in (0, SOME_FAILED):
        raise RuntimeError(done.stderr.strip())
    return done.stdout + done.stderr
