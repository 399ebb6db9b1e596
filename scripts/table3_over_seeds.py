#!/usr/bin/env python3
"""Table 3 over many seeds: runs `solar-uav plan` for each seed, then prints the mean and
standard deviation of each figure for the three algorithms, and the planner's criteria
(feasible and validated; Algorithm 2 vs 1 on residual energy; Algorithm 3 vs 2 on time).
Besides Table 3's columns it prints consumption and harvest per hour of flight, and, from each
tour's trajectory.csv, the time-weighted mean altitude, the share of time within 50 m of the
top of the sampling band, and the altitude at the end minus the altitude at the start.

It also prints the regeneration of eq. (8) as written (energy returned by negative motor power,
and the share of the time with it; both zero under floor-at-zero).

usage: scripts/table3_over_seeds.py [--seeds 1-20] [--k 5000] [--bin target/release/solar-uav]
                                    [--out out/seeds] [--report] [--no-run] [SCENARIO]
(plans run with --no-report unless --report is given: summary.json and the CSVs are the same;
--no-run plans nothing and reads the outputs a previous run left in --out)
"""
import argparse, csv, json, math, os, subprocess, sys

p = argparse.ArgumentParser()
p.add_argument("--seeds", default="1-20")
p.add_argument("--k", type=int, default=None)
p.add_argument("--bin", default="target/release/solar-uav")
p.add_argument("--out", default="out/seeds")
p.add_argument("--report", action="store_true", help="also write each plan's plots and report.html")
p.add_argument("--no-run", action="store_true", help="read the outputs already in --out instead of planning")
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
    if not a.report:
        cmd += ["--no-report"]
    if not a.no_run:
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode not in (0, 1):
            sys.exit(f"seed {seed}: exit {r.returncode}: {r.stderr}")
    summary = json.load(open(os.path.join(out, "summary.json")))
    s = summary["algorithms"]
    z_top = summary.get("scenario", {}).get("planner", {}).get("sample_z_max_m")
    for k in algs:
        if not s[k]["feasible"]:
            continue
        h = s[k]["completion_time_h"]
        s[k]["consumed_per_h_w"] = s[k]["energy_consumed_wh"] / h
        s[k]["harvested_per_h_w"] = s[k]["energy_harvested_wh"] / h
        traj = os.path.join(out, k, "trajectory.csv")
        if os.path.exists(traj):
            with open(traj) as f:
                t, z, pm = zip(*((float(r["t_s"]), float(r["z_m"]), float(r["p_motor_w"]))
                                 for r in csv.DictReader(f)))
            dt = [t[i + 1] - t[i] for i in range(len(t) - 1)]
            zm = [(z[i] + z[i + 1]) / 2 for i in range(len(t) - 1)]
            # p_motor_w of a row is the motor power over the sub-step that starts there
            s[k]["regenerated_wh"] = sum(-min(pm[i], 0.0) * dt[i] for i in range(len(dt))) / 3600
            s[k]["negative_motor_share"] = sum(dt[i] for i in range(len(dt)) if pm[i] < 0) / sum(dt)
            s[k]["mean_z_m"] = sum(d * m for d, m in zip(dt, zm)) / sum(dt)
            if z_top is not None:
                s[k]["near_top"] = sum(d for d, m in zip(dt, zm) if m >= z_top - 50) / sum(dt)
            s[k]["end_minus_start_z_m"] = z[-1] - z[0]
    rows.append((seed, s))
    print(f"seed {seed}: " + "  ".join(
        f"{k}: " + (f"{s[k]['completion_time_h']:.2f} h {s[k]['residual_energy_wh']:.1f} Wh" if s[k]["feasible"] else "infeasible")
        for k in algs), file=sys.stderr)

def stats(key, alg, scale=1.0):
    v = [s[alg][key] * scale for _, s in rows if s[alg]["feasible"] and key in s[alg]]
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
                          ("consumption per hour [W]", "consumed_per_h_w", 1),
                          ("harvest per hour [W]", "harvested_per_h_w", 1),
                          ("mean altitude [m]", "mean_z_m", 1),
                          ("time within 50 m of the sampling band's top [%]", "near_top", 100),
                          ("end − start altitude [m]", "end_minus_start_z_m", 1),
                          ("regenerated by negative motor power [Wh]", "regenerated_wh", 1),
                          ("time at negative motor power [%]", "negative_motor_share", 100),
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
