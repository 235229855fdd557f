#!/usr/bin/python3
"""Draws the paper's Figs. 4 and 5 from `freeflight kinematics` output.

Fig. 4: the basic wing kinematics over one cycle (positional, elevation, feathering angles and the
anatomical stroke plane angle) from the first CSV. Fig. 5: the positional angle and the ASPA over the
free-flight cycles for every CSV given (the paper: Case 1 blue, Case 2 red).

  build/bin/freeflight kinematics cases/drosophila/case1.yaml --output output/k1
  build/bin/freeflight kinematics cases/drosophila/case2.yaml --output output/k2
  scripts/plot_kinematics.py output/k1/kinematics.csv output/k2/kinematics.csv \
      --labels "Case 1" "Case 2" --out docs/figures
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


from figure_out import figure_folder  # noqa: E402

def read(path):
    # Line 1 is the '#' units line, line 2 the column names.
    try:
        data = np.genfromtxt(path, delimiter=",", names=True, skip_header=1)
    except (OSError, ValueError) as e:
        sys.exit(f"plot_kinematics.py: cannot read {path}: {str(e)[:300]}")
    for col in ("t_over_T", "right_positional_deg", "aspa_deg"):
        if col not in data.dtype.names:
            sys.exit(f"plot_kinematics.py: {path} has no column {col}: is it a `freeflight kinematics` CSV?")
    return data


def fig4(d, cycle, out):
    sel = (d["t_over_T"] >= cycle - 1) & (d["t_over_T"] <= cycle)
    s = d["t_over_T"][sel] - (cycle - 1)
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    ax.plot(s, d["right_positional_deg"][sel], "b-", label="positional")
    ax.plot(s, d["right_elevation_deg"][sel], "r-", label="elevation")
    ax.plot(s, d["right_feathering_deg"][sel], "g-", label="feathering")
    ax.plot(s, d["aspa_deg"][sel], "k-", label="ASPA")
    ax.axhline(0.0, color="0.7", lw=0.5)
    ax.set_xlabel("t/T in the cycle")
    ax.set_ylabel("angle [deg]")
    ax.set_xlim(0, 1)
    ax.set_title(f"Basic wing kinematics (cycle {cycle}; paper Fig. 4)")
    ax.legend(loc="lower left", fontsize=8, ncol=2)
    fig.tight_layout()
    path = os.path.join(out, "kinematics_fig4.png")
    fig.savefig(path, dpi=120)
    return path


def fig5(datas, labels, first, last, out):
    colors = ["b", "r", "g", "m", "c", "k"]
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6.4, 5.0), sharex=True)
    for i, (d, lab) in enumerate(zip(datas, labels)):
        sel = (d["t_over_T"] >= first) & (d["t_over_T"] <= last)
        c = colors[i % len(colors)]
        a1.plot(d["t_over_T"][sel], d["right_positional_deg"][sel], c + "-", lw=1, label=lab)
        a2.plot(d["t_over_T"][sel], d["aspa_deg"][sel], c + "-", lw=1, label=lab)
    a1.set_ylabel("positional [deg]")
    a2.set_ylabel("ASPA [deg]")
    a2.set_xlabel("cycles (t/T)")
    a1.set_title("Prescribed kinematics in free flight (paper Fig. 5)")
    a1.legend(fontsize=8)
    fig.tight_layout()
    path = os.path.join(out, "kinematics_fig5.png")
    fig.savefig(path, dpi=120)
    return path


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("csv", nargs="+", help="kinematics.csv files written by `freeflight kinematics`")
    p.add_argument("--labels", nargs="+", help="legend labels, one per CSV")
    p.add_argument("--cycle", type=int, default=1, help="cycle drawn in Fig. 4 (default 1)")
    p.add_argument("--free", type=float, nargs=2, default=[5.0, 12.0], metavar=("FROM", "TO"),
                   help="t/T range of Fig. 5 (default 5 12: the free flight)")
    p.add_argument("--out", help="folder for the two PNG files (default: the first CSV's folder)")
    a = p.parse_args()
    labels = a.labels or [os.path.basename(os.path.dirname(os.path.abspath(c))) or c for c in a.csv]
    if len(labels) != len(a.csv):
        sys.exit("plot_kinematics.py: give one label per CSV")
    a.out = figure_folder("plot_kinematics.py", a.out, os.path.dirname(a.csv[0]) or ".")
    datas = [read(c) for c in a.csv]
    print(fig4(datas[0], a.cycle, a.out))
    print(fig5(datas, labels, a.free[0], a.free[1], a.out))


if __name__ == "__main__":
    main()
