#!/usr/bin/python3
"""Plots the lid-driven cavity's centre lines against Ghia, Ghia & Shin (1982) to PNG.

  build/bin/freeflight cases/validation/cavity.yaml --output output/cavity
  scripts/plot_cavity.py output/cavity [--re 100] [--out output/cavity/cavity.png]
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "tests", "validation", "data")


from figure_out import figure_path  # noqa: E402

def read_line(path):
    try:
        return np.genfromtxt(path, delimiter=",", names=True, skip_header=1)
    except (OSError, ValueError) as e:
        sys.exit(f"plot_cavity.py: cannot read {path}: {str(e)[:200]}")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("output", help="the run's output folder (with lines/u_vertical.csv, lines/v_horizontal.csv)")
    p.add_argument("--re", type=int, default=100, choices=[100, 1000], help="Ghia column to compare with")
    p.add_argument("--out", help="PNG file, or a folder for cavity.png (default OUTPUT/cavity.png)")
    a = p.parse_args()
    u = read_line(os.path.join(a.output, "lines", "u_vertical.csv"))
    v = read_line(os.path.join(a.output, "lines", "v_horizontal.csv"))
    gu = np.genfromtxt(os.path.join(DATA, "ghia1982_u_vertical_centreline.csv"), delimiter=",", names=True,
                       skip_header=1)
    gv = np.genfromtxt(os.path.join(DATA, "ghia1982_v_horizontal_centreline.csv"), delimiter=",", names=True,
                       skip_header=1)
    cu, cv = f"u_re{a.re}", f"v_re{a.re}"
    rms_u = np.sqrt(np.mean((np.interp(gu["y"], u["y"], u["u"]) - gu[cu]) ** 2))
    rms_v = np.sqrt(np.mean((np.interp(gv["x"], v["x"], v["v"]) - gv[cv]) ** 2))
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 4))
    a1.plot(u["u"], u["y"], "b-", label="freeflight")
    a1.plot(gu[cu], gu["y"], "ko", mfc="none", label="Ghia et al. 1982")
    a1.set_xlabel("u on x = 0.5")
    a1.set_ylabel("y")
    a1.set_title(f"RMS difference {rms_u:.4f}")
    a1.legend(fontsize=8)
    a2.plot(v["x"], v["v"], "b-", label="freeflight")
    a2.plot(gv["x"], gv[cv], "ko", mfc="none", label="Ghia et al. 1982")
    a2.set_xlabel("x")
    a2.set_ylabel("v on y = 0.5")
    a2.set_title(f"RMS difference {rms_v:.4f}")
    fig.suptitle(f"Lid-driven cavity, Re = {a.re}")
    fig.tight_layout()
    out = figure_path("plot_cavity.py", a.out, "cavity.png", a.output)
    fig.savefig(out, dpi=110)
    print(f"{out}: RMS u {rms_u:.4f}, RMS v {rms_v:.4f} (of the lid speed)")


if __name__ == "__main__":
    main()
