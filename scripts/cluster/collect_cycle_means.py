#!/usr/bin/python3
"""Cycle means of a sweep's runs in one CSV: for every run folder (its timeseries.csv, and sweep.txt
when the run came from sweep.sbatch), one row per complete wingbeat cycle with the mean aerodynamic
force and torque over that cycle.

    scripts/cluster/collect_cycle_means.py OUTPUT_BASE/run_* --out sweep_cycle_means.csv
"""
import argparse
import csv
import math
import os
import sys

COLUMNS = ["Fx", "Fy", "Fz", "Nx", "Ny", "Nz"]


def read_timeseries(path):
    with open(path) as f:
        lines = [l for l in f if not l.startswith("#")]
    reader = csv.DictReader(lines)
    rows = [r for r in reader]
    if not rows or "t_over_T" not in rows[0]:
        raise ValueError(f"{path}: not a flier's timeseries.csv (no t_over_T column)")
    return rows


def cycle_means(rows):
    """Means over each complete cycle c (c < t/T <= c + 1), trapezoidal in t/T."""
    by_cycle = {}
    for a, b in zip(rows, rows[1:]):
        ta, tb = float(a["t_over_T"]), float(b["t_over_T"])
        c = math.ceil(tb - 1e-9) - 1
        if tb - ta <= 0:
            continue
        acc = by_cycle.setdefault(c, {"span": 0.0, **{k: 0.0 for k in COLUMNS}})
        acc["span"] += tb - ta
        for k in COLUMNS:
            acc[k] += 0.5 * (float(a[k]) + float(b[k])) * (tb - ta)
    out = []
    for c in sorted(by_cycle):
        acc = by_cycle[c]
        if abs(acc["span"] - 1.0) > 1e-6:
            continue  # an incomplete cycle
        out.append((c + 1, {k: acc[k] for k in COLUMNS}))
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("runs", nargs="+", help="run output folders")
    p.add_argument("--out", required=True, help="the CSV to write")
    a = p.parse_args()
    rows = []
    for run in a.runs:
        ts = os.path.join(run, "timeseries.csv")
        if not os.path.isfile(ts):
            print(f"collect_cycle_means.py: {run}: no timeseries.csv, skipped", file=sys.stderr)
            continue
        sweep = ""
        if os.path.isfile(os.path.join(run, "sweep.txt")):
            with open(os.path.join(run, "sweep.txt")) as f:
                sweep = f.read().strip()
        try:
            means = cycle_means(read_timeseries(ts))
        except ValueError as e:
            print(f"collect_cycle_means.py: {e}", file=sys.stderr)
            return 2
        for cycle, m in means:
            rows.append([run, sweep, cycle] + [f"{m[k]:.9g}" for k in COLUMNS])
    if not rows:
        print("collect_cycle_means.py: no complete cycle in any run", file=sys.stderr)
        return 2
    with open(a.out, "w", newline="") as f:
        f.write("# freeflight cycle means per run: Fx..Fz [N] aerodynamic force (global axes), Nx..Nz [N m] "
                "torque about the CM (body axes), means over complete cycles (cycle c: c-1 < t/T <= c)\n")
        w = csv.writer(f)
        w.writerow(["run", "sweep", "cycle"] + [k + "_mean" for k in COLUMNS])
        w.writerows(rows)
    print(f"collect_cycle_means.py: {len(rows)} rows from {len(a.runs)} runs -> {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
