#!/usr/bin/python3
"""Plots the unsteady flow validation cases against their exact solutions to PNG.

  build/bin/freeflight cases/validation/taylor_green.yaml --output output/taylor_green
  scripts/plot_validation.py taylor_green output/taylor_green    # KE/KE0 against exp(-4 nu t)

  build/bin/freeflight cases/validation/stokes_plate.yaml --output output/stokes_plate
  scripts/plot_validation.py stokes output/stokes_plate          # u at y = delta/2, delta, 2 delta

  build/bin/freeflight cases/validation/taylor_green_overset.yaml --output output/tgo
  scripts/plot_validation.py taylor_green_line output/tgo        # u, v on the lines against the exact field

  build/bin/freeflight cases/validation/sphere_re100.yaml --output output/sphere
  scripts/plot_validation.py sphere output/sphere                # C_D (Clift, Grace & Weber at the case's Re), L_s / D, separation angle

  build/bin/freeflight cases/validation/sphere_re100.yaml --set fluid.reynolds=300 --set time.mode=unsteady \
      --set time.dt=0.05 --set time.end=300 --output output/sphere300
  scripts/plot_validation.py sphere_wake output/sphere300 [--from T] [--series FILE]
      # mean C_D and lift after t = T (default: the record's second half), the side force's spectrum and
      # Strouhal number (Johnson & Patel 1999 at Re = 300); --series writes C_D, C_y, C_z(t), <= 500 rows

  build/bin/freeflight cases/validation/settling_sphere.yaml --output output/settling
  scripts/plot_validation.py settling output/settling            # terminal velocity (ten Cate et al. 2002, E4), approach to the floor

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


from figure_out import figure_path  # noqa: E402

def fail(msg):
    sys.exit(f"plot_validation.py: {msg}")


def read_csv(path):
    try:
        return np.genfromtxt(path, delimiter=",", names=True, skip_header=1)
    except (OSError, ValueError) as e:
        fail(f"cannot read {path}: {str(e)[:200]}")


def resolved_value(out, key):
    """The first `key: number` of OUTPUT/case.resolved.yaml."""
    path = os.path.join(out, "case.resolved.yaml")
    try:
        text = open(path).read()
    except OSError as e:
        fail(f"cannot read {path}: {e}")
    m = re.search(rf"^\s*{key}:\s*([0-9.eE+-]+)", text, re.M)
    if not m:
        fail(f"{path} has no {key}")
    return float(m.group(1))


def reynolds(out):
    return resolved_value(out, "reynolds")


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


def taylor_green_line(out, png):
    nu = 1.0 / reynolds(out)
    h = read_csv(os.path.join(out, "flow_history.csv"))
    t = float(np.atleast_1d(h["t"])[-1])
    F = np.exp(-2 * nu * t)
    names = sorted(f[:-4] for f in os.listdir(os.path.join(out, "lines")) if f.endswith(".csv") and "_step" not in f)
    if not names:
        fail(f"{out}/lines has no line files")
    fig, ax = plt.subplots(1, len(names), figsize=(5 * len(names), 4), squeeze=False)
    for a, name in zip(ax[0], names):
        d = read_csv(os.path.join(out, "lines", name + ".csv"))
        ue = np.sin(d["x"]) * np.cos(d["y"]) * F
        ve = -np.cos(d["x"]) * np.sin(d["y"]) * F
        err = max(np.abs(d["u"] - ue).max(), np.abs(d["v"] - ve).max())
        print(f"Taylor-Green line {name} at t = {t:g}: max |u - u_exact|, |v - v_exact| = {err:.3e}")
        a.plot(d["s"], d["u"], "o", ms=3, label="u freeflight")
        a.plot(d["s"], ue, "k-", lw=1, label="u exact")
        a.plot(d["s"], d["v"], "s", ms=3, label="v freeflight")
        a.plot(d["s"], ve, "k--", lw=1, label="v exact")
        a.set_xlabel("s along the line [L_ref]")
        a.set_title(name)
        a.legend(fontsize=8)
    fig.suptitle(f"Taylor-Green vortex at t = {t:g}")
    fig.tight_layout()
    fig.savefig(png, dpi=120)


# Published values for the sphere in a uniform stream, by Reynolds number U D / nu. C_D: the standard
# drag curve of Clift, Grace & Weber (1978, Table 5.2), C_D = 24/Re (1 + 0.1935 Re^0.6305) for
# 20 < Re <= 260 and log10 C_D = 1.6435 - 1.1242 w + 0.1558 w^2 (w = log10 Re) for 260 < Re <= 1500
# (1.087 at Re = 100, 0.653 at 300). Recirculation length and separation angle where a published value is
# held: Johnson & Patel (1999) at Re = 100 (L_s/D = 0.87, separation about 127 deg from the front).
SPHERE_BUBBLE = {100: (0.87, 127.0)}


def sphere_cd(re):
    """Clift, Grace & Weber's standard drag curve, 20 < Re <= 1500; None outside."""
    if 20 < re <= 260:
        return 24.0 / re * (1.0 + 0.1935 * re ** 0.6305)
    if 260 < re <= 1500:
        w = np.log10(re)
        return 10 ** (1.6435 - 1.1242 * w + 0.1558 * w * w)
    return None


def reynolds_of(out):
    path = os.path.join(out, "case.resolved.yaml")
    try:
        text = open(path).read()
    except OSError as e:
        fail(f"cannot read {path}: {e}")
    m = re.search(r"^fluid:\n(?:[ ].*\n)*?[ ]+reynolds:\s*([0-9.eE+-]+)", text, re.M)
    if not m:
        fail(f"{path} has no fluid.reynolds: is it a flow case?")
    return float(m.group(1))


def separation_angle(out):
    """Angle from the front stagnation point where the meridional velocity on the first layer of nodes off
    the sphere's wall (the newest snapshot's `sphere` block, flow along +x) turns back; None without one."""
    import glob
    snaps = sorted(glob.glob(os.path.join(out, "snapshots", "snapshot_*.h5")))
    if not snaps:
        return None
    import h5py
    with h5py.File(snaps[-1], "r") as f:
        if "blocks/sphere" not in f:
            return None
        b = f["blocks/sphere"]
        X = np.stack([b[c][1] for c in "xyz"], -1).reshape(-1, 3)
        centre = np.stack([b[c][0] for c in "xyz"], -1).reshape(-1, 3).mean(axis=0)
        U = np.stack([b[c][1] for c in "uvw"], -1).reshape(-1, 3)
    r = X - centre
    rhat = r / np.linalg.norm(r, axis=1)[:, None]
    front = np.array([-1.0, 0.0, 0.0])
    cos = np.clip(rhat @ front, -1.0, 1.0)
    theta = np.degrees(np.arccos(cos))
    sin = np.sqrt(np.maximum(1.0 - cos * cos, 1e-30))
    perp = (rhat - cos[:, None] * front) / sin[:, None]
    e_theta = -sin[:, None] * front + cos[:, None] * perp
    u_theta = np.einsum("ij,ij->i", U, e_theta)
    edges = np.arange(0.0, 181.0, 3.0)
    mids, means = [], []
    for a, c in zip(edges[:-1], edges[1:]):
        sel = (theta >= a) & (theta < c)
        if sel.any():
            mids.append(0.5 * (a + c)), means.append(u_theta[sel].mean())
    mids, means = np.array(mids), np.array(means)
    i = np.where((mids[:-1] > 60) & (means[:-1] > 0) & (means[1:] <= 0))[0]
    if not len(i):
        return None
    k = i[0]
    return mids[k] + (mids[k + 1] - mids[k]) * means[k] / (means[k] - means[k + 1])


def sphere(out, png):
    Re = reynolds_of(out)
    ref = sphere_cd(Re)
    f = read_csv(os.path.join(out, "forces.csv"))
    last = f[-1] if f.ndim else f
    q = 0.5 * np.pi / 4.0
    cd, cdp = last["Fx"] / q, last["Fpx"] / q
    against = (f"Clift, Grace & Weber {ref:.4f}, {100 * (cd / ref - 1):+.1f}%" if ref else
               "no published value held for this Re")
    print(f"sphere: Re = {Re:g}: C_D = {cd:.4f} ({against}), pressure {cdp:.4f}, "
          f"friction {cd - cdp:.4f}, side forces {np.hypot(last['Fy'], last['Fz']) / q:.2e}")
    bubble = SPHERE_BUBBLE.get(int(round(Re))) if abs(Re - round(Re)) < 1e-9 else None
    x = u = None
    wake = os.path.join(out, "lines", "wake.csv")
    if os.path.exists(wake):
        w = read_csv(wake)
        x, u = w["x"], w["u"]
        i = np.where((u[:-1] < 0) & (u[1:] >= 0))[0]
        if len(i):
            x0 = x[i[0]] + (x[i[0] + 1] - x[i[0]]) * (-u[i[0]]) / (u[i[0] + 1] - u[i[0]])
            print(f"sphere: recirculation length L_s / D = {x0 - 0.5:.3f} "
                  f"({f'published {bubble[0]} (Johnson & Patel)' if bubble else 'no published value held for this Re'})")
    theta_s = separation_angle(out)
    if theta_s is not None:
        print(f"sphere: separation angle {theta_s:.1f} deg from the front stagnation point "
              f"({f'published about {bubble[1]:g} (Johnson & Patel)' if bubble else 'no published value held for this Re'})")
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    ax[0].plot(f["step"], f["Fx"] / q, "-")
    if ref:
        ax[0].axhline(ref, color="k", ls=":", label=f"{ref:.3f} (Clift, Grace & Weber)")
        ax[0].legend()
    ax[0].set_xlabel("iteration")
    ax[0].set_ylabel("C_D")
    if x is not None:
        ax[1].plot(x, u, "-")
        ax[1].axhline(0, color="k", lw=0.5)
        if bubble:
            ax[1].axvline(0.5 + bubble[0], color="k", ls=":", label="end of the published bubble")
            ax[1].legend(fontsize=8)
        ax[1].set_xlabel("x / D on the wake axis")
        ax[1].set_ylabel("u / U")
    fig.suptitle(f"Sphere, Re = {Re:g}")
    fig.tight_layout()
    fig.savefig(png, dpi=120)

# Johnson & Patel (1999), J. Fluid Mech. 378, 19: the sphere's periodic wake at Re = 300 (hairpin shedding):
# Strouhal number, mean drag and mean lift coefficients.
JOHNSON_PATEL_300 = {"St": 0.137, "CD": 0.656, "CL": 0.069}


def sphere_wake(out, png, start=None, series=None):
    f = read_csv(os.path.join(out, "forces.csv"))
    Re = reynolds_of(out)
    q = 0.5 * np.pi / 4.0
    t, cd, cy, cz = f["t"], f["Fx"] / q, f["Fy"] / q, f["Fz"] / q
    if len(t) < 16 or not np.all(np.diff(t) > 0):
        fail(f"{out}/forces.csv: sphere_wake needs an unsteady run's force history (rising t, 16 rows or more)")
    t0 = 0.5 * (t[0] + t[-1]) if start is None else start
    w = t >= t0
    if w.sum() < 16:
        fail(f"fewer than 16 rows after t = {t0:g}")
    ref = JOHNSON_PATEL_300 if abs(Re - 300) < 1e-9 else None
    cl = np.hypot(cy[w], cz[w])
    def vs(v, k):
        return f" (Johnson & Patel {ref[k]}: {100 * (v / ref[k] - 1):+.1f}%)" if ref else ""
    print(f"sphere_wake: Re = {Re:g}, t = {t[w][0]:.4g} to {t[w][-1]:.4g} D/U: mean C_D {cd[w].mean():.4f}"
          f"{vs(cd[w].mean(), 'CD')}, mean lift {cl.mean():.4f}{vs(cl.mean(), 'CL')}")
    # The side force's fluctuation along its direction of largest variance, and its spectrum. Each component's
    # slow drift (a cubic over the window: the wake's plane turning slowly) is taken off first: it is not shedding.
    def detrended(c):
        return c - np.polyval(np.polyfit(t[w] - t[w].mean(), c, 3), t[w] - t[w].mean())
    side = np.stack([detrended(cy[w]), detrended(cz[w])])
    e = np.linalg.eigh(side @ side.T)[1][:, -1]
    s = e @ side
    dt = np.median(np.diff(t[w]))
    ti = np.arange(t[w][0], t[w][-1], dt)
    si = np.interp(ti, t[w], s) * np.hanning(len(ti))
    spec = np.abs(np.fft.rfft(si)) ** 2
    freq = np.fft.rfftfreq(len(ti), dt)
    rms = np.sqrt(np.mean(s ** 2))
    k = 1 + int(np.argmax(spec[1:])) if len(spec) > 3 else 0
    if rms < 1e-2 * max(cl.mean(), 1e-12) or k < 3:
        print(f"sphere_wake: no shedding: the side force's fluctuation about its trend (RMS {rms:.2e}) is below 1% of "
              f"its mean or has fewer than 3 periods in the window: a steady wake")
    else:
        if 1 <= k < len(spec) - 1:  # the peak between bins: a parabola through the log of three
            a, b, c = np.log(spec[k - 1:k + 2] + 1e-300)
            k = k + 0.5 * (a - c) / (a - 2 * b + c)
        St = k * (freq[1] - freq[0])
        print(f"sphere_wake: Strouhal number {St:.4f} (f D / U of the side force){vs(St, 'St')}, its RMS "
              f"fluctuation {rms:.4f}, C_D's {np.std(cd[w]):.4f}")
    if series:
        step = max(1, int(np.ceil(len(t) / 500)))
        with open(series, "w") as o:
            o.write(f"# sphere at Re = {Re:g} from {out}/forces.csv, every {step} rows: t [D/U]; C_D, C_y, C_z "
                    "(force / (rho U^2 pi D^2 / 8))\nt,CD,Cy,Cz\n")
            for i in range(0, len(t), step):
                o.write(f"{t[i]:.6g},{cd[i]:.6g},{cy[i]:.6g},{cz[i]:.6g}\n")
        print(f"sphere_wake: wrote {series}")
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    ax[0].plot(t, cd, "-", label="C_D")
    ax[0].plot(t, np.hypot(cy, cz), "-", label="|C_L| (side force)")
    if ref:
        ax[0].axhline(ref["CD"], color="C0", ls=":", label=f"mean C_D {ref['CD']} (Johnson & Patel)")
        ax[0].axhline(ref["CL"], color="C1", ls=":", label=f"mean C_L {ref['CL']} (Johnson & Patel)")
    ax[0].axvline(t0, color="k", lw=0.5)
    ax[0].set_ylim(0, 1.6 * max(cd[w].mean(), ref["CD"] if ref else 0.0))  # not the impulsive start's peak
    ax[0].set_xlabel("t [D/U]")
    ax[0].legend(fontsize=8)
    ax[1].semilogy(freq[1:], spec[1:] + 1e-300, "-")
    if ref:
        ax[1].axvline(ref["St"], color="k", ls=":", label=f"St {ref['St']} (Johnson & Patel)")
        ax[1].legend(fontsize=8)
    ax[1].set_xlim(0, min(1.0, freq[-1]))
    ax[1].set_xlabel("f D / U")
    ax[1].set_ylabel("side-force power (after t0)")
    fig.suptitle(f"Sphere wake, Re = {Re:g}")
    fig.tight_layout()
    fig.savefig(png, dpi=120)


# ten Cate, Nieuwstad, Derksen & Van den Akker (2002), Phys. Fluids 14, 4012: experiment E4 (sphere D = 15 mm,
# rho_s = 1120 kg/m^3, fluid 960 kg/m^3 and 0.058 Pa s, released with its bottom 120 mm above the floor of a
# 100 x 100 x 160 mm box). The measured velocity against time (tests/validation/data, digitised); the paper's
# u_inf = 0.128 m/s is the terminal velocity in an unbounded fluid (Abraham's correlation at Re 31.9 gives it).
TEN_CATE_E4_U_INF = 0.128
TEN_CATE_E4_DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "validation", "data",
                                "ten_cate2002_e4_velocity.csv")


def crossing(t, v, level):
    """The first time v(t) reaches `level`, interpolated between samples (None if it never does)."""
    i = np.where(v >= level)[0]
    if not len(i):
        return None
    k = i[0]
    if k == 0:
        return t[0]
    return t[k - 1] + (level - v[k - 1]) / (v[k] - v[k - 1]) * (t[k] - t[k - 1])


def ten_cate_e4():
    """The measurement: t, v, its plateau (the mean over t = 0.75-1.06 s) and the gap to the floor [m] from the
    impact backwards (the integral of v from t to the impact: the release height is not needed)."""
    e = np.genfromtxt(TEN_CATE_E4_DATA, delimiter=",", names=True, skip_header=1)
    t, v = e["t"], e["v"]
    plateau = float(v[(t >= 0.75) & (t <= 1.06)].mean())
    fallen = np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * np.diff(t))])
    return t, v, plateau, fallen[-1] - fallen


def approach(gap, v, vmax, at):
    """The velocity's loss against its largest where the gap first falls to `at` [D] (None if it does not)."""
    i = np.where(gap <= at)[0]
    if not len(i) or i[0] == 0:
        return None
    k = i[0]
    vk = v[k - 1] + (at - gap[k - 1]) / (gap[k] - gap[k - 1]) * (v[k] - v[k - 1])
    return vk / vmax - 1


def settling(out, png):
    d = read_csv(os.path.join(out, "timeseries.csv"))
    D = resolved_value(out, "diameter")
    t, z, vz = d["t"], d["Z"], d["Vz"]
    v, gap = -vz, (z - D / 2) / D
    k = int(np.argmax(v))
    ut = v[k]
    e4 = abs(D - 0.015) < 1e-9 and abs(resolved_value(out, "density") - 960.0) < 1e-9
    against = ""
    if e4:
        te, ve, plateau, gap_e = ten_cate_e4()
        against = (f"; ten Cate et al. E4 measured {plateau:.4f} m/s: {100 * (ut / plateau - 1):+.1f}% "
                   f"(their unbounded u_inf {TEN_CATE_E4_U_INF}: {100 * (ut / TEN_CATE_E4_U_INF - 1):+.1f}%)")
    print(f"settling: terminal velocity {ut:.4f} m/s (the largest |V_z|, at t = {t[k]:.3f} s, gap to the floor "
          f"{gap[k]:.2f} D{against})")
    t95 = crossing(t, v, 0.95 * ut)
    line = f"settling: 95% of it at t = {t95:.3f} s"
    if e4:
        line += f" (measured: 95% of {plateau:.4f} at t = {crossing(te, ve, 0.95 * plateau):.3f} s)"
        m = (te > 0) & (te <= min(t[k], 1.06))
        if m.sum() >= 3:
            rms = np.sqrt(np.mean((np.interp(te[m], t, v) - ve[m]) ** 2))
            line += f"; v(t) against the measurement for t <= {te[m][-1]:.2f} s: RMS {rms:.4f} m/s ({100 * rms / plateau:.1f}%)"
    print(line)
    slow = np.where((np.arange(len(t)) > k) & (v <= 0.5 * ut))[0]
    if len(slow):
        print(f"settling: approach to the floor: half the terminal velocity at t = {t[slow[0]]:.3f} s, gap "
              f"{gap[slow[0]]:.3f} D")
    for at in (1.0, 0.6, 0.3):
        ours = approach(gap[k:], v[k:], ut, at)
        if ours is None:
            continue
        line = f"settling: at a gap of {at:g} D the velocity is {100 * ours:+.1f}% of its largest"
        if e4:
            ke = int(np.argmax(ve))
            theirs = approach(gap_e[ke:] / D, ve[ke:], ve.max(), at)
            if theirs is not None:
                line += f" (measured {100 * theirs:+.1f}%)"
        print(line)
    print(f"settling: final gap {gap[-1]:.3f} D at t = {t[-1]:.3f} s, V_z = {vz[-1]:.4f} m/s")
    w = np.sqrt(d["Wx"] ** 2 + d["Wy"] ** 2 + d["Wz"] ** 2)
    print(f"settling: symmetry: largest |X|, |Y| {np.max(np.hypot(d['X'], d['Y'])) / D:.2e} D, |V_x|, |V_y| "
          f"{np.max(np.hypot(d['Vx'], d['Vy'])):.2e} m/s, |omega| {np.max(w):.2e} rad/s")
    fig, ax = plt.subplots(1, 3, figsize=(14, 4))
    ax[0].plot(t, v, "-", label="freeflight")
    ax[2].plot(gap, v, "-", label="freeflight")
    if e4:
        ax[0].plot(te, ve, "ko", ms=3, label="measured (ten Cate et al. 2002, E4)")
        ax[0].axhline(TEN_CATE_E4_U_INF, color="k", ls=":", label=f"u_inf {TEN_CATE_E4_U_INF} m/s (unbounded)")
        ax[1].plot(te, 0.12 / D - (np.concatenate([[0.0], np.cumsum(0.5 * (ve[1:] + ve[:-1]) * np.diff(te))])) / D,
                   "ko", ms=3, label="measured, integrated")
        ax[2].plot(gap_e / D, ve, "ko", ms=3, label="measured (gap from the impact)")
    ax[0].set_xlabel("t [s]")
    ax[0].set_ylabel("settling velocity -V_z [m/s]")
    ax[0].legend(fontsize=8)
    ax[1].plot(t, gap, "-", label="freeflight")
    ax[1].set_xlabel("t [s]")
    ax[1].set_ylabel("gap to the floor / D")
    ax[1].legend(fontsize=8)
    ax[2].set_xlim(0, 3)
    ax[2].set_xlabel("gap to the floor / D")
    ax[2].set_ylabel("settling velocity [m/s]")
    ax[2].legend(fontsize=8)
    fig.suptitle(f"Settling sphere, D = {D * 1e3:g} mm")
    fig.tight_layout()
    fig.savefig(png, dpi=120)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("case", choices=["taylor_green", "taylor_green_line", "stokes", "sphere", "sphere_wake", "settling"])
    p.add_argument("output", help="the run's output folder")
    p.add_argument("--out", help="PNG file, or a folder for CASE.png (default OUTPUT/CASE.png)")
    p.add_argument("--from", dest="start", type=float, help="sphere_wake: the means and spectrum from this t [D/U]")
    p.add_argument("--series", help="sphere_wake: write the reduced force history (<= 500 rows) to this CSV")
    a = p.parse_args()
    png = figure_path("plot_validation.py", a.out, f"{a.case}.png", a.output)
    if a.case == "sphere_wake":
        sphere_wake(a.output, png, a.start, a.series)
    else:
        {"taylor_green": taylor_green, "taylor_green_line": taylor_green_line, "stokes": stokes,
         "sphere": sphere, "settling": settling}[a.case](a.output, png)
    print(f"plot_validation.py: wrote {png}")


if __name__ == "__main__":
    main()
