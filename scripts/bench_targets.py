#!/usr/bin/env python3
"""Measures the performance targets that are whole runs rather than hot paths
(criterion has those: `cargo bench -p solar-uav-setup --bench hot_paths`),
and prints a Markdown table with each target marked met or not met.

    cargo build --release -p solar-uav
    cargo build --release -p solar-uav-setup --example make_bench_inputs --example dem_load_and_shadow
    python3 scripts/bench_targets.py [--out out/bench] [--quick]

Every run is pinned to one core with `taskset -c 0` (the targets are for one
thread unless stated; the plan command runs Algorithms 1 and 2 on two threads,
which then share the core), except the two-thread sweep. Wall time and peak
resident size come from GNU time (`/usr/bin/time -f '%e %M'`). Inputs that are
larger than the built-in scenario are made by the make_bench_inputs example
(deterministic). Figures depend on the machine and its load: the table says
which machine and the load average when it ran.
"""
import argparse
import json
import os
import platform
import re
import subprocess
import sys
import time

p = argparse.ArgumentParser()
p.add_argument("--out", default="out/bench")
p.add_argument("--target-dir", default=os.environ.get("CARGO_TARGET_DIR", "target"))
p.add_argument("--quick", action="store_true", help="fewer repetitions and K values")
args = p.parse_args()

release = os.path.join(args.target_dir, "release")
BIN = os.path.join(release, "solar-uav")
MAKE = os.path.join(release, "examples", "make_bench_inputs")
DEM = os.path.join(release, "examples", "dem_load_and_shadow")
for exe in (BIN, MAKE, DEM):
    if not os.path.exists(exe):
        sys.exit(f"missing {exe}: build it first (see this script's doc)")
os.makedirs(args.out, exist_ok=True)
inputs = os.path.join(args.out, "inputs")


def timed(cmd, one_core=True, check_rc=(0,)):
    """(wall_s, peak_rss_mib, stdout) of cmd under GNU time."""
    tfile = os.path.join(args.out, "time.txt")
    full = ["/usr/bin/time", "-o", tfile, "-f", "%e %M"] + cmd
    if one_core:
        full = ["taskset", "-c", "0"] + full
    r = subprocess.run(full, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode not in check_rc:
        sys.exit(f"{' '.join(cmd)} exited {r.returncode}:\n{r.stderr[-2000:]}")
    wall, rss_kb = open(tfile).read().split()[-2:]
    return float(wall), int(rss_kb) / 1024.0, r.stdout


def median(xs):
    xs = sorted(xs)
    n = len(xs)
    return xs[n // 2] if n % 2 else 0.5 * (xs[n // 2 - 1] + xs[n // 2])


PAPER = ["--methods", "rrt,rrt_star,shortened"]


def plan(scenario, k=None, out="plan", extra=(), summary=None):
    """(wall_s, peak_rss_mib, {method: feasible}) of `solar-uav plan`; `summary`, a
    dict, receives summary.json."""
    cmd = [BIN, "plan"] + ([scenario] if scenario else [])
    cmd += ["--out", os.path.join(args.out, out), "--no-report"]
    if k is not None:
        cmd += ["--k", str(k)]
    cmd += list(extra)
    wall, rss, _ = timed(cmd, check_rc=(0, 1))
    with open(os.path.join(args.out, out, "summary.json")) as f:
        s = json.load(f)
    if summary is not None:
        summary.update(s)
    feasible = {a: s["algorithms"][a]["feasible"] for a in s["algorithms"]}
    return wall, rss, feasible


rows = []


def row(target, measured, met, note=""):
    rows.append((target, measured, "met" if met else "**not met**", note))
    print(f"{target}: {measured} -> {'met' if met else 'NOT MET'} {note}", file=sys.stderr)


subprocess.run([MAKE, inputs], check=True, stdout=subprocess.DEVNULL)
load0 = os.getloadavg()[0]
started = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())

# 1. The built-in plan, K = 5000, all three algorithms.
reps = 1 if args.quick else 3
runs = [plan(None, out="builtin", extra=PAPER) for _ in range(reps)]
t5000 = median([r[0] for r in runs])
rss5000 = median([r[1] for r in runs])
row(
    "built-in scenario, Algorithms 1+2+3, K = 5000: <= 1 s wall (aim 0.25 s)",
    f"{t5000:.2f} s (median of {reps}; whole command: load, plan, validate, write), {rss5000:.0f} MiB",
    t5000 <= 1.0,
)

# 2. Growth with K: time and memory.
ks = [5000, 40000] if args.quick else [5000, 10000, 20000, 40000]
growth = {5000: (t5000, rss5000)}
for k in ks:
    if k not in growth:
        w, r, _ = plan(None, k=k, out=f"k{k}", extra=PAPER)
        growth[k] = (w, r)
ratio = growth[40000][0] / growth[5000][0]
row(
    "K = 40 000 plan costs <= 10x the K = 5000 plan",
    f"{growth[40000][0]:.2f} s vs {t5000:.2f} s: {ratio:.1f}x",
    ratio <= 10.0,
)
mem = ", ".join(f"K={k}: {growth[k][1]:.0f} MiB" for k in sorted(growth))
# Linear growth: peak RSS is an affine function of K (fixed terrain, clearance and shadow maps
# plus trees proportional to K): the least-squares line through the points misses none by more
# than 5 % of the largest, and the slope is positive.
ksorted = sorted(growth)
xs = [float(k) for k in ksorted]
ys = [growth[k][1] for k in ksorted]
mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
sxx = sum((x - mx) ** 2 for x in xs)
slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx > 0 else 0.0
worst = max(abs(y - (my + slope * (x - mx))) for x, y in zip(xs, ys))
incs = [
    (growth[b][1] - growth[a][1]) / ((b - a) / 1000.0)
    for a, b in zip(ksorted, ksorted[1:])
]
linear = len(xs) >= 3 and slope > 0 and worst <= 0.05 * max(ys)
row(
    "memory grows linearly with K (affine fit within 5 % of the largest, >= 3 K values)",
    f"peak RSS {mem}; affine fit {slope * 1000:.2f} MiB per 1000 samples, worst miss {worst:.1f} MiB"
    + " (increments: " + ", ".join(f"{i:.1f}" for i in incs) + " MiB per 1000)",
    linear,
)

# 3. 30 sites over 100 km x 100 km: order, plan (three algorithms) and validate.
w30, r30, f30 = plan(os.path.join(inputs, "thirty_sites.toml"), out="thirty")
row(
    "30-site synthetic scenario over 100 km x 100 km: order, plan (every method) and validate <= 15 s",
    f"{w30:.1f} s, {r30:.0f} MiB, feasible {sum(f30.values())}/{len(f30)}",
    w30 <= 15.0 and all(f30.values()),
)

# 4. A 3601 x 3601 DEM: load + shadow structures for 3 h; a 4-site plan's peak RSS.
wdem, rdem, out = timed([DEM, os.path.join(inputs, "srtm_four_sites.toml"), "3"])
kv = dict(x.split("=") for x in out.split())
row(
    "3601 x 3601 DEM: load + shadow structures for a 3 h mission <= 5 s",
    f"{float(kv['total_s']):.1f} s (load {float(kv['load_s']):.1f} s onto {kv['nodes']} nodes, "
    f"{kv['slices']} shadow maps {float(kv['shadow_s']):.1f} s, {kv['shadow_mib']} MiB)",
    float(kv["total_s"]) <= 5.0,
)
wp, rp, fp = plan(
    os.path.join(inputs, "srtm_four_sites.toml"),
    out="srtm",
    extra=["--memory-budget-mb", "100000"],
)
row(
    "4-site plan on the 3601 x 3601 DEM: peak RSS <= 1.5 GB",
    f"{rp:.0f} MiB ({wp:.0f} s, feasible {sum(fp.values())}/{len(fp)})",
    rp <= 1536.0,
)

# 5. Two SRTM tiles side by side, four sites 35 km apart, the default mission region.
for arc, limit, rss_limit in (("3", 20.0, None), ("1", 60.0, 1536.0)):
    s2 = {}
    w, r, f = plan(os.path.join(inputs, f"srtm{arc}", "two_tiles.toml"), out=f"srtm{arc}", summary=s2)
    fastest = s2["algorithms"]["fastest"]
    bound = fastest["lower_bound_h"]
    ratio = fastest["completion_over_bound"] if fastest.get("feasible") else float("inf")
    mem = f", peak RSS {r:.0f} MiB" + (f" (<= {rss_limit / 1024:.1f} GB)" if rss_limit else "")
    row(
        f"two {arc}\u2033 SRTM tiles, 4 sites 35 km apart: plan (every method) <= {limit:.0f} s"
        + (", peak RSS <= 1.5 GB" if rss_limit else "")
        + "; fastest within 1.3x of the lower bound",
        f"{w:.1f} s{mem}, feasible {sum(f.values())}/{len(f)}; fastest {ratio:.2f}x of {bound:.2f} h",
        w <= limit and (rss_limit is None or r <= rss_limit) and ratio <= 1.3 and all(f.values()),
    )

# 6. Sweeps on 2 threads against 1: runs on 1 and on 2 threads taken in turn (the machine's speed
# drifts over minutes, which a single pair would read as a speed-up or a loss), the ratio of the
# medians.
sweep = [BIN, "sweep", "k", "--k", "500,1000,2000", "--seeds", "1-4", "--quiet"]
pairs = []
for _ in range(1 if args.quick else 3):
    w1, _, _ = timed(sweep + ["--out", os.path.join(args.out, "sweep1"), "--threads", "1"], one_core=False)
    w2, _, _ = timed(sweep + ["--out", os.path.join(args.out, "sweep2"), "--threads", "2"], one_core=False)
    pairs.append((w1, w2))
w1 = median([a for a, _ in pairs])
w2 = median([b for _, b in pairs])
each = ", ".join(f"{a:.1f}/{b:.1f}" for a, b in pairs)
row(
    "sweeps on 2 threads >= 1.7x faster than on 1",
    f"`sweep k --k 500,1000,2000 --seeds 1-4`: {w1:.1f} s on 1 thread, {w2:.1f} s on 2 "
    f"(medians of {len(pairs)}, taken in turn: {each} s): {w1 / w2:.2f}x",
    w1 / w2 >= 1.7,
)

# 7. The default sweeps on 2 threads, against a fifth of the 75 s and 197 s that `sweep k` and
# `sweep start-time` took on the towers terrain when this target was set (not in --quick).
# `sweep k`, the shorter, is the median of three runs, as the plans are.
if not args.quick:
    for name, limit, runs in (("k", 75.0 / 5, 3), ("start-time", 197.0 / 5, 1)):
        walls = [
            timed(
                [BIN, "sweep", name, "--out", os.path.join(args.out, f"sweep-{name}"), "--threads", "2", "--quiet"],
                one_core=False,
            )[0]
            for _ in range(runs)
        ]
        w = median(walls)
        row(
            f"default `sweep {name}` on 2 threads <= {limit:.1f} s",
            f"{w:.1f} s" + (f" (median of {runs}: {', '.join(f'{x:.1f}' for x in walls)} s)" if runs > 1 else ""),
            w <= limit,
        )

cpu = platform.processor() or platform.machine()
try:
    for line in open("/proc/cpuinfo"):
        if line.startswith("model name"):
            cpu = line.split(":", 1)[1].strip()
            break
except OSError:
    pass
print(f"\nMeasured {started} on {os.cpu_count()} cores ({cpu}), load average {load0:.2f} at the start, "
      f"{os.getloadavg()[0]:.2f} at the end; `python3 scripts/bench_targets.py{' --quick' if args.quick else ''}`.\n")
print("| target | measured | verdict |")
print("|---|---|---|")
for t, m, v, n in rows:
    print(f"| {t} | {m} | {v} |")
