#!/usr/bin/env python3
"""Table 3 over many seeds: runs `solar-uav plan` for each seed, then prints the mean and
standard deviation of each figure for the three algorithms, and the issue's comparisons
(feasible and validated; Algorithm 2 vs 1 on residual energy; Algorithm 3 vs 2 on time).

usage: scripts/table3_over_seeds.py [--seeds 1-20] [--k 5000] [--bin target/release/solar-uav]
                                    [--out out/seeds] [SCENARIO]
"""
import argparse, json, math, os, subprocess, sys

p = argparse.ArgumentParser()
p.add_argument("--seeds", default="1-20")
p.add_argument("--k", type=int, default=None)
p.add_argument("--bin", default="target/release/solar-uav")
p.add_argument("--out", default="out/seeds")
p.add_argument("scenario", nargs="?")
a = p.parse_args()
lo, hi = (int(x) for x in a.seeds.split("-"))
algs = ["rrt", "rrt_star", "shortened"]
rows = []
for seed in range(lo, hi + 1):
    out = os.path.join(a.out, str(seed))
    cmd = [a.bin, "plan"] + ([a.scenario] if a.scenario else []) + ["--out", out, "--seed", str(seed)]
    if a.k:
        cmd += ["--k", str(a.k)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode not in (0, 1):
        sys.exit(f"seed {seed}: exit {r.returncode}: {r.stderr}")
    s = json.load(open(os.path.join(out, "summary.json")))["algorithms"]
    rows.append((seed, s))
    print(f"seed {seed}: " + "  ".join(
        f"{k}: " + (f"{s[k]['completion_time_h']:.2f} h {s[k]['residual_energy_wh']:.1f} Wh" if s[k]["feasible"] else "infeasible")
        for k in algs), file=sys.stderr)

def stats(key, alg, scale=1.0):
    v = [s[alg][key] * scale for _, s in rows if s[alg]["feasible"]]
    if not v:
        return "—"
    m = sum(v) / len(v)
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else 0.0
    return f"{m:.2f} ± {sd:.2f}"

n = len(rows)
print(f"| {n} seeds ({a.seeds}) | Algorithm 1 (rrt) | Algorithm 2 (rrt_star) | Algorithm 3 (shortened) |")
print("|---|---|---|---|")
print("| feasible and validated | " + " | ".join(str(sum(1 for _, s in rows if s[k]["feasible"] and s[k]["validated"])) for k in algs) + " |")
for label, key, scale in [("completion time [h]", "completion_time_h", 1), ("residual energy [Wh]", "residual_energy_wh", 1),
                          ("energy consumption [Wh]", "energy_consumed_wh", 1), ("energy harvesting [Wh]", "energy_harvested_wh", 1),
                          ("energy wasted [Wh]", "energy_wasted_wh", 1), ("in-shadow ratio [%]", "in_shadow_ratio", 100),
                          ("planning time [s]", "planning_time_s", 1)]:
    print(f"| {label} | " + " | ".join(stats(key, k, scale) for k in algs) + " |")
both = [(s["rrt"], s["rrt_star"], s["shortened"]) for _, s in rows if s["rrt"]["feasible"] and s["rrt_star"]["feasible"]]
ge = sum(1 for r1, r2, _ in both if r2["residual_energy_wh"] >= r1["residual_energy_wh"] - 1e-9)
m1 = sum(r1["residual_energy_wh"] for r1, _, _ in both) / max(len(both), 1)
m2 = sum(r2["residual_energy_wh"] for _, r2, _ in both) / max(len(both), 1)
pairs = [(s["rrt_star"], s["shortened"]) for _, s in rows if s["rrt_star"]["feasible"] and s["shortened"]["feasible"]]
shorter = sum(1 for r2, r3 in pairs if r3["completion_time_h"] < r2["completion_time_h"] - 1e-9 and r3["residual_energy_wh"] > 0)
print()
print(f"- Algorithm 2 residual ≥ Algorithm 1: {ge} of {len(both)} seeds where both are feasible; means {m2:.2f} vs {m1:.2f} Wh")
print(f"- Algorithm 3 strictly shorter than Algorithm 2 with positive residual energy: {shorter} of {len(pairs)} seeds")
