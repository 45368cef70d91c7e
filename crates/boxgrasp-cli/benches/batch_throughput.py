#!/usr/bin/env python3
"""Issue 14's throughput check: trials per CPU-second of `boxgrasp batch` against `boxgrasp
simulate` on the same poses (BENCHMARKS.md, "Dataset runs").

The 100 objects: the 29 PaCMan scans as STL, PLY and PCD (87), 8 of the STL meshes written as
OBJ, and the 5 built-ins. `batch` plans and simulates them all; then `simulate` runs once per
object, as a user without `batch` would, on the grasps `batch` planned. Both get `--threads 2`.
CPU time is user + system of the processes (`/usr/bin/time`). The trials of both must be
identical, and the script says so.

    cargo build --release
    python3 crates/boxgrasp-cli/benches/batch_throughput.py [--boxes 5 --per-box 8] [--work DIR]

Needs ../shared/data/pacman (skips, saying so, without it) and GNU time at /usr/bin/time.
"""

import argparse
import glob
import json
import os
import shlex
import shutil
import struct
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
PACMAN = os.path.join(ROOT, "..", "shared", "data", "pacman", "laser")


def stl_triangles(path):
    data = open(path, "rb").read()
    if data[:5] == b"solid" and b"facet" in data[:300]:
        vertices = [tuple(map(float, line.split()[1:4]))
                    for line in data.decode().splitlines() if line.strip().startswith("vertex")]
    else:
        count = struct.unpack("<I", data[80:84])[0]
        vertices = []
        for i in range(count):
            f = struct.unpack("<12f", data[84 + 50 * i: 84 + 50 * i + 48])
            vertices += [f[3:6], f[6:9], f[9:12]]
    return [vertices[i:i + 3] for i in range(0, len(vertices), 3)]


def write_obj(triangles, path):
    index, lines, faces = {}, [], []
    for triangle in triangles:
        face = []
        for v in triangle:
            if v not in index:
                index[v] = len(index) + 1
                lines.append("v %r %r %r" % v)
            face.append(index[v])
        faces.append("f %d %d %d" % tuple(face))
    with open(path, "w") as f:
        f.write("\n".join(lines + faces) + "\n")


def timed(command, log):
    """Runs `command` under GNU time; returns (wall, cpu) seconds."""
    times = log + ".time"
    with open(log, "w") as out:
        subprocess.run(["/usr/bin/time", "-f", "%e %U %S", "-o", times, *command],
                       stdout=out, stderr=subprocess.STDOUT, check=True)
    wall, user, system = map(float, open(times).read().split()[-3:])
    return wall, user + system


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--boxes", default="5")
    parser.add_argument("--per-box", default="8")
    parser.add_argument("--work", default=os.path.join(ROOT, "target", "batch-throughput"))
    parser.add_argument("--objects", type=int, default=100, help="the first N objects only")
    parser.add_argument("--bin", default=os.path.join(ROOT, "target", "release", "boxgrasp"))
    args = parser.parse_args()
    if not os.path.isdir(PACMAN):
        print(f"skipped: {PACMAN} not found (the PaCMan scans)")
        return 0
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(os.path.join(args.work, "obj"))
    os.makedirs(os.path.join(args.work, "sim"))
    os.chdir(args.work)

    lines = []
    for ext in ("stl", "ply", "pcd"):
        for path in sorted(glob.glob(f"{PACMAN}/**/*.{ext}", recursive=True)):
            lines.append(f"{path} --units mm")
    for path in sorted(glob.glob(f"{PACMAN}/**/*.stl", recursive=True))[:8]:
        obj = os.path.join("obj", os.path.basename(path)[:-4] + ".obj")
        write_obj(stl_triangles(path), obj)
        lines.append(f"{obj} --units mm")
    lines += [f"builtin:{name}" for name in ("mug", "pot", "plate", "bowl", "box")]
    lines = lines[:args.objects]
    open("manifest.txt", "w").write("\n".join(lines) + "\n")

    flags = ["--boxes", args.boxes, "--per-box", args.per_box, "--success-criterion", "authors",
             "--threads", "2"]
    batch_wall, batch_cpu = timed(
        [args.bin, "batch", "manifest.txt", "--out", "ds", "--progress", "none", *flags], "batch.log")

    ids = json.load(open("ds/batch.json"))["objects"]
    sim_wall = sim_cpu = 0.0
    trials = 0
    identical = 0
    for line, oid in zip(lines, ids):
        source, *columns = shlex.split(line)
        grasps = f"ds/objects/{oid}/grasps.json"
        out = f"sim/{oid}.json"
        wall, cpu = timed([args.bin, "simulate", source, *columns, "--grasps", grasps,
                           "--success-criterion", "authors", "--threads", "2", "--out", out],
                          f"sim/{oid}.log")
        sim_wall += wall
        sim_cpu += cpu
        ours = json.load(open(out))["trials"]
        theirs = json.load(open(f"ds/objects/{oid}/results.json"))["trials"]
        trials += len(ours)
        identical += ours == theirs

    print(f"{len(ids)} objects, {trials} trials; trials identical on {identical} of {len(ids)} objects")
    print(f"batch:    wall {batch_wall:7.1f} s  cpu {batch_cpu:7.1f} s  {trials / batch_cpu:.3f} trials per CPU-second")
    print(f"simulate: wall {sim_wall:7.1f} s  cpu {sim_cpu:7.1f} s  {trials / sim_cpu:.3f} trials per CPU-second")
    print(f"batch / simulate, trials per CPU-second: {sim_cpu / batch_cpu:.3f}")
    return 0 if identical == len(ids) else 1


if __name__ == "__main__":
    sys.exit(main())
