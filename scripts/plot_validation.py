#!/usr/bin/python3
"""Plots the unsteady flow validation cases against their exact solutions to PNG.

  build/bin/freeflight cases/validation/taylor_green.yaml --output output/taylor_green
  scripts/plot_validation.py taylor_green output/taylor_green    # KE/KE0 against exp(-4 nu t)

  build/bin/freeflight cases/validation/stokes_plate.yaml --output output/stokes_plate
  scripts/plot_validation.py stokes output/stokes_plate          # u at y = delta/2, delta, 2 delta

Prints the comparison figures (relative energy error; amplitude and phase errors at the three depths,
fitted over the last period) and writes OUTPUT/CASE.png. Reads nu from OUTPUT/case.resolved.yaml.
"""
import argparse
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def fail(msg):
    sys.exit(f"plot_validation.py: {msg}")


def read_csv(path):
    try:
        return np.genfromtxt(path, delimiter=",", names=True, skip_header=1)
    except (OSError, ValueError) as e:
        fail(f"cannot read {path}: {str(e)[:200]}")


def reynolds(out):
    path = os.path.join(out, "case.resolved.yaml")
    try:
        text = open(path).read()
    except OSError as e:
        fail(f"cannot read {path}: {e}")
    m = re.search(r"^\s*reynolds:\s*([0-9.eE+-]+)", text, re.M)
    if not m:
        fail(f"{path} has no fluid.reynolds")
    return float(m.group(1))


def taylor_green(out, png):
    nu = 1.0 / reynolds(out)
    h = read_csv(os.path.join(out, "flow_history.csv"))
    t, ke = h["t"], h["kinetic_energy"]
    ratio, exact = ke / ke[0], np.exp(-4 * nu * t)
    err = np.abs(ratio - exact) / exact
    print(f"Taylor-Green: nu = {nu:g}, t = {t[-1]:g}: KE/KE0 = {ratio[-1]:.6f}, exp(-4 nu t) = {exact[-1]:.6f}, "
          f"relative difference {err[-1]:.2e} (largest over the run {err.max():.2e})")
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    ax[0].plot(t, exact, "k-", label="exp(-4 nu t)")
    ax[0].plot(t, ratio, "o", ms=4, label="freeflight")
    ax[0].set_xlabel("t [t_ref]")
    ax[0].set_ylabel("KE / KE(0)")
    ax[0].legend()
    ax[1].plot(t[1:], err[1:], "o-", ms=3)
    ax[1].set_xlabel("t [t_ref]")
    ax[1].set_ylabel("relative error of KE/KE(0)")
    fig.suptitle("Taylor-Green vortex: kinetic energy decay")
    fig.tight_layout()
    fig.savefig(png, dpi=120)


def stokes(out, png):
    nu, omega = 1.0 / reynolds(out), 1.0
    delta = np.sqrt(2 * nu / omega)
    d = read_csv(os.path.join(out, "probes.csv"))
    period = 2 * np.pi / omega
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    for m in sorted(set(d["probe"].astype(int))):
        r = d[d["probe"] == m]
        t, u, y = r["t"], r["u"], r["y"][0]
        last = t > t.max() - period + 1e-9
        a = 2 * np.mean(u[last] * np.cos(omega * t[last]))
        c = 2 * np.mean(u[last] * np.sin(omega * t[last]))
        amp, phase = np.hypot(a, c), np.arctan2(c, a)
        amp_exact, phase_exact = np.exp(-y / delta), y / delta
        print(f"Stokes plate y = {y / delta:.3g} delta: amplitude {amp:.5f} (exact {amp_exact:.5f}, "
              f"{100 * (amp / amp_exact - 1):+.2f}%), phase {phase:.5f} rad (exact {phase_exact:.5f}, "
              f"{100 * (phase / phase_exact - 1):+.2f}%)")
        ax[0].plot(t, u, lw=1, label=f"y = {y / delta:.2g} delta")
        ax[0].plot(t, amp_exact * np.cos(omega * t - phase_exact), "k:", lw=0.8)
    ax[0].set_xlabel("t [t_ref]")
    ax[0].set_ylabel("u [u_ref]")
    ax[0].legend(fontsize=8)
    ax[0].set_title("probes (dotted: exact periodic state)")
    line = os.path.join(out, "lines", "profile.csv")
    if os.path.exists(line):
        p = read_csv(line)
        tf = d["t"].max()
        yy = p["y"]
        ax[1].plot(p["u"], yy / delta, "o", ms=3, label="freeflight")
        ax[1].plot(np.exp(-yy / delta) * np.cos(omega * tf - yy / delta), yy / delta, "k-", label="exact")
        ax[1].set_xlabel("u [u_ref]")
        ax[1].set_ylabel("y / delta")
        ax[1].set_title(f"profile at t = {tf:.4g}")
        ax[1].legend(fontsize=8)
    fig.suptitle("Stokes' second problem")
    fig.tight_layout()
    fig.savefig(png, dpi=120)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("case", choices=["taylor_green", "stokes"])
    p.add_argument("output", help="the run's output folder")
    p.add_argument("--out", help="PNG file (default OUTPUT/CASE.png)")
    a = p.parse_args()
    png = a.out or os.path.join(a.output, f"{a.case}.png")
    (taylor_green if a.case == "taylor_green" else stokes)(a.output, png)
    print(f"plot_validation.py: wrote {png}")


if __name__ == "__main__":
    main()
