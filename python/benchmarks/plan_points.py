"""`Object.from_points` plus `plan` from Python on the built-in mug sampled to N points (default
100 000), median of 7 runs: the numpy copy into Rust is counted. Compare with
`cargo run --release -p boxgrasp --example plan_points [N]`.

    python3 python/benchmarks/plan_points.py [N]
"""

import statistics
import sys
import time

import boxgrasp

n = int(sys.argv[1]) if len(sys.argv) > 1 else 100_000
points = boxgrasp.load("builtin:mug", sample=n).points
seconds = []
for _ in range(7):
    start = time.perf_counter()
    obj = boxgrasp.Object.from_points(points, up="z", units="m")
    plan = boxgrasp.plan(obj)
    seconds.append(time.perf_counter() - start)
print(
    f"python: from_points + plan on {n} points: median {statistics.median(seconds) * 1e3:.1f} ms "
    f"({len(plan)} poses)"
)
