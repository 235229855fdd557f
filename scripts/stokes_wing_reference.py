#!/usr/bin/python3
"""The exact viscous force on a wing started impulsively along its span (Stokes' first problem on the wing).

  scripts/stokes_wing_reference.py [--re 155] [--times 0.01,0.02,...] [--check]

A cylinder of any cross-section, infinitely long, started impulsively along its axis with speed U in fluid
at rest (or held in a stream started at t = 0) carries only the axial velocity u, and u obeys the heat
equation in the cross-section plane, u_t = nu (u_xx + u_yy), with u = U on the wall and u = 0 far away. The
force per unit length is F' = mu U times the integral over the wall of -d(phi)/dn, phi = 1 - u/U. At early
times it tends to mu U P / sqrt(pi nu t) (P the perimeter); the edges add to that.

The section here is freeflight's wing section (src/grid/generators.cpp, fly_wing_shape): an ellipse with
semi-axes chord/2 and min(0.02 L_w, chord)/2. Solved in elliptic coordinates (x = f cosh xi cos eta,
y = f sinh xi sin eta), where the wall is xi = xi0 and the wall flux integral is int d(phi)/d(xi) d(eta) (the
metric cancels), on a quarter of the section (symmetric in both axes), a grid clustered at the wall,
Lie-split implicit steps (xi, then eta), dt growing geometrically from 1e-8. The wing's force is the sum
over its span of the sections' (the planform of validation/peer/openfoam/revolving/wing.py; the root and
tip caps are left out: the strip theory of the finite wing).

Non-dimensional as freeflight's flow cases: c_m = 1, U = 1, rho = 1, mu = nu = 1 / Re. `--check` repeats the
solution with half the time steps and twice the points, and prints the differences. `--discrete-1d` prints
what freeflight's discretisation does to the same problem in one dimension (a flat wall, the wing grid's
wall-normal distribution of n points from 0.005 to 1 c_m, BDF2 at dt = 0.002, the viscous face coefficient
nu / V with V the mean of the two points' volumes (flow.viscous_volume: point_mean) or the face's own
cell (face), and the force's one-sided second-order wall gradient): the ratio to the exact 1 / sqrt(pi nu t).
"""
import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "validation/peer/openfoam/revolving"))
import wing  # noqa: E402  (Maeda's planform, freeflight's section)


def thomas(lo, di, up, rhs):
    """Solve tridiagonal systems along axis 0 (vectorised over axis 1)."""
    n = di.shape[0]
    c = np.empty_like(di)
    d = np.empty_like(rhs)
    c[0] = up[0] / di[0]
    d[0] = rhs[0] / di[0]
    for i in range(1, n):
        m = di[i] - lo[i] * c[i - 1]
        c[i] = up[i] / m
        d[i] = (rhs[i] - lo[i] * d[i - 1]) / m
    x = np.empty_like(rhs)
    x[-1] = d[-1]
    for i in range(n - 2, -1, -1):
        x[i] = d[i] - c[i] * x[i + 1]
    return x


def section_flux(a, b, nu, times, n_xi=240, n_eta=160, growth=1.012, dt_max=2e-4):
    """The wall-flux integral of -d(phi)/dn round the ellipse (semi-axes a >= b) at the given times."""
    a = max(a, b * 1.0005)
    f = math.sqrt(a * a - b * b)
    xi0 = math.atanh(b / a)
    # xi clustered at the wall: the first step a physical 2e-4 at the ends of the minor axis
    d1 = 2e-4 / math.hypot(f * math.sinh(xi0), f)
    reach = 8 * math.sqrt(nu * max(times)) + 2 * a
    xi_max = math.asinh(reach / f)
    r = 1.0
    while d1 * (r ** n_xi - 1) / (r - 1) < xi_max - xi0 if r > 1 else d1 * n_xi < xi_max - xi0:
        r += 1e-4
    xi = xi0 + np.concatenate([[0.0], np.cumsum(d1 * r ** np.arange(n_xi))])
    eta = np.linspace(0.0, 0.5 * math.pi, n_eta + 1)
    XI, ETA = np.meshgrid(xi, eta, indexing="ij")
    coef = nu / (f * f * (np.sinh(XI) ** 2 + np.sin(ETA) ** 2))
    hm = np.diff(xi)
    phi = np.zeros_like(XI)
    phi[0] = 1.0
    deta = eta[1] - eta[0]
    t, dt, out, k = 0.0, 1e-8, [], 0
    times = sorted(times)
    while k < len(times):
        step = min(dt, times[k] - t)
        # xi direction (interior nodes 1..n_xi-1; phi = 1 at the wall, 0 at xi_max)
        lo = np.zeros_like(phi); di = np.ones_like(phi); up = np.zeros_like(phi)
        hl, hr = hm[:-1][:, None], hm[1:][:, None]
        w = 2.0 / (hl + hr)
        lo[1:-1] = -step * coef[1:-1] * w / hl
        up[1:-1] = -step * coef[1:-1] * w / hr
        di[1:-1] = 1.0 - lo[1:-1] - up[1:-1]
        rhs = phi.copy()
        rhs[0], rhs[-1] = 1.0, 0.0
        phi = thomas(lo, di, up, rhs)
        # eta direction: Neumann (mirror) at both ends
        g = step * coef.T / deta ** 2        # (eta, xi)
        lo = -g.copy(); up = -g.copy(); di = 1.0 + 2.0 * g
        up[0] = -2.0 * g[0]; lo[-1] = -2.0 * g[-1]
        rhs = phi.T.copy()
        sol = thomas(lo, di, up, rhs).T
        sol[0], sol[-1] = 1.0, 0.0
        phi = sol
        t += step
        if abs(t - times[k]) < 1e-15:
            h1, h2 = hm[0], hm[1]
            dphi = (-(2 * h1 + h2) / (h1 * (h1 + h2)) * phi[0] + (h1 + h2) / (h1 * h2) * phi[1]
                    - h1 / (h2 * (h1 + h2)) * phi[2])
            vals = -dphi
            integral = deta * (vals.sum() - 0.5 * (vals[0] + vals[-1]))
            out.append(4.0 * integral)
            k += 1
        dt = min(dt * growth, dt_max)
    return np.array(out)


def perimeter(a, b):
    if a + b <= 0:
        return 0.0
    h = ((a - b) / (a + b)) ** 2
    return math.pi * (a + b) * (1 + 3 * h / (10 + math.sqrt(4 - 3 * h)))


def wing_force(re, times, n_span=24, **kw):
    """The strip sum over the span of mu * flux: the spanwise viscous force (rho = U = c_m = 1)."""
    st = wing.stations(n_span)
    nu = 1.0 / re
    ys = np.array([s[0] for s in st])
    a = np.array([s[2] for s in st])
    b = np.array([s[3] for s in st])
    flux = np.array([section_flux(ai, bi, nu, times, **kw) if ai > 0 else np.zeros(len(times))
                     for ai, bi in zip(a, b)])   # (span, time); the root and tip stations have no section
    # trapezoidal sum over the stations (their spacing along y)
    wts = np.gradient(ys)
    wts[0], wts[-1] = 0.5 * (ys[1] - ys[0]), 0.5 * (ys[-1] - ys[-2])
    F = nu * (flux * wts[:, None]).sum(0)
    P = sum(perimeter(ai, bi) * w for ai, bi, w in zip(a, b, wts))
    return F, P


def discrete_1d(n, face, re, times, dt=0.002, first=0.005, total=1.0):
    """freeflight's wall-normal diffusion in 1-D: the wall flux ratio to the exact at the given times."""
    nu = 1.0 / re
    lo, hi = 1.0, 2.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if sum(first * mid ** m for m in range(n - 1)) < total:
            lo = mid
        else:
            hi = mid
    r = 0.5 * (lo + hi)
    x = np.concatenate([[0.0], np.cumsum(first * r ** np.arange(n - 1))])
    x *= total / x[-1]
    xg = np.concatenate([[-x[1]], x, [2 * x[-1] - x[-2]]])   # the ghosts: the mirror and the last spacing
    V = 0.5 * (xg[2:] - xg[:-2])                             # the points' volumes (central differences)
    g = nu / (0.5 * (V[:-1] + V[1:])) if face == "point_mean" else nu / np.diff(x)
    A = np.zeros((n, n))
    for k in range(1, n - 1):
        A[k, k - 1], A[k, k + 1], A[k, k] = g[k - 1], g[k], -(g[k - 1] + g[k])
    u, uold, t, out = np.ones(n), None, 0.0, {}
    u[0] = 0.0
    for _ in range(int(round(max(times) / dt))):
        if uold is None:
            M, rhs = np.diag(V) / dt - A, V * u / dt
        else:
            M, rhs = 1.5 * np.diag(V) / dt - A, V * (2 * u - 0.5 * uold) / dt
        M[0], M[-1] = 0.0, 0.0
        M[0, 0], M[-1, -1], rhs[0], rhs[-1] = 1.0, 1.0, 0.0, 1.0
        uold, u = u, np.linalg.solve(M, rhs)
        t += dt
        for tt in times:
            if abs(t - tt) < 1e-9:
                du = (-3 * u[0] + 4 * u[1] - u[2]) / 2
                dx = (-3 * x[0] + 4 * x[1] - x[2]) / 2
                out[tt] = du / dx * math.sqrt(math.pi * nu * tt)
    return r, out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--re", type=float, default=155.0)
    ap.add_argument("--times", default="0.01,0.02,0.05,0.1,0.15,0.2")
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--discrete-1d", action="store_true")
    a = ap.parse_args()
    times = [float(x) for x in a.times.split(",")]
    if a.discrete_1d:
        for n in (13, 25, 49):
            for face in ("point_mean", "face"):
                r, o = discrete_1d(n, face, a.re, times)
                print(f"{n} points (ratio {r:.3f}), {face:10s}: " + "  ".join(f"t {t:g}: {v:.3f}" for t, v in o.items()))
        return
    F, P = wing_force(a.re, times)
    nu = 1.0 / a.re
    print(f"Re {a.re:g}: wetted perimeter integral {P:.5f} c_m^2 (S = {wing.stats()['S']:.4f}, 2S = "
          f"{2 * wing.stats()['S']:.4f})")
    print("t        F_visc (rho U^2 c_m^2)   flat-plate limit P/sqrt(pi nu t) mu   ratio")
    for t, v in zip(times, F):
        lim = nu * P / math.sqrt(math.pi * nu * t)
        print(f"{t:7.4f}  {v:.6e}            {lim:.6e}                        {v / lim:.4f}")
    if a.check:
        F2, _ = wing_force(a.re, times, n_xi=480, n_eta=320, growth=1.006, dt_max=1e-4)
        F3, _ = wing_force(a.re, times, n_span=48)
        for t, v, v2, v3 in zip(times, F, F2, F3):
            print(f"check t {t:.4f}: 2x points, 1/2 steps {v2 / v - 1:+.2e}; 2x span stations {v3 / v - 1:+.2e}")


if __name__ == "__main__":
    main()
