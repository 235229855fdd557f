#!/usr/bin/python3
"""One wing, no body: freeflight's wing block beside OpenFOAM runs of the same kinematics, in the same units.

  single_wing.py --kin KINEMATICS_CSV --ff FREEFLIGHT_OUTPUT [--block N] [--of CASE_DIR ...] [--csv OUT]
                 [--windows mid|half] [--label NAME ...]

freeflight: FREEFLIGHT_OUTPUT/forces.csv, the rows of block N (the right wing's block; default: the last
block), SI, global axes. OpenFOAM: CASE_DIR/postProcessing/forces/0/force.dat (non-dimensional, rho = u_ref =
c_m = 1, the mesh's axes), turned to freeflight's global axes by R_G_mesh of CASE_DIR/case_info.txt and scaled
by 1.225 u_ref^2 c_m^2 (u_ref of case_info.txt). Both are then one wing's force in newtons.

Printed per window: the wing's lift 2 F_z in units of the fly's weight Mg (what both wings would carry if
the left one mirrored it), the horizontal force 2 F_x / Mg, and the viscous share of F_z (1 - Fp_z / F_z).
Windows: `mid` the middle 40% of each half-stroke of revolving_wing.yaml (t/T k/2 + 0.15 .. k/2 + 0.35, where
the sweep rate is steady), with C_L = F_z / (0.5 rho Omega^2 S r2^2), Omega = |dphi/dt| (post.py's clean
normalisation); `half` the half-strokes (the sign of dphi/dt) and the cycles.
"""
import argparse
import math
import re
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import wing  # noqa: E402

MG = 0.96e-6 * 9.80665       # N, the fly's weight (cases/drosophila, flier.mass x gravity)
RHO, C_M, F_HZ = 1.225, 0.80e-3, 218.0


def case_info(case):
    info = {}
    for line in open(Path(case) / "case_info.txt"):
        k, _, v = line.strip().partition(" ")
        info[k] = v
    return info


def load_of(case):
    info = case_info(case)
    if "R_G_mesh" in info:
        R = np.array([float(x) for x in info["R_G_mesh"].split()]).reshape(3, 3)
    else:   # written before --motion general: the revolving wing's frame, the wing frame at phi = 80 deg
        import make_case as mc
        R = mc.rz(-math.radians(mc.PHI0)) @ mc.R0
    rows = []
    for line in open(Path(case) / "postProcessing/forces/0/force.dat"):
        if line.startswith("#"):
            continue
        v = [float(x) for x in re.findall(r"[-+0-9.eE]+", line)]
        if len(v) >= 10:
            rows.append(v[:10])
    a = np.array(rows)
    _, idx = np.unique(a[:, 0], return_index=True)
    a = a[idx]
    scale = RHO * float(info["u_ref"]) ** 2 * C_M ** 2
    return dict(s=a[:, 0] / float(info["T_nd"]), F=a[:, 1:4] @ R.T * scale, Fp=a[:, 4:7] @ R.T * scale,
                u_ref=float(info["u_ref"]))


def load_ff(out, block):
    d = np.genfromtxt(Path(out) / "forces.csv", delimiter=",", names=True, skip_header=1, invalid_raise=False)
    if block is None:
        block = int(d["block"].max())
    m = d["block"] == block
    F = np.column_stack([d["Fx"][m], d["Fy"][m], d["Fz"][m]])
    Fp = np.column_stack([d["Fpx"][m], d["Fpy"][m], d["Fpz"][m]])
    return dict(s=d["t"][m] * F_HZ, F=F, Fp=Fp)


def windows(kin, kind, s_end):
    k = np.genfromtxt(kin, delimiter=",", names=True, skip_header=1)
    if kind == "mid":
        n = int(math.floor(s_end * 2 + 1e-9))
        return [(f"half-stroke {i + 1}", i / 2 + 0.15, i / 2 + 0.35) for i in range(n)]
    s, rate = k["t_over_T"], k["positional_rate_deg_s"]
    cuts = [0.0] + list(s[1:][np.sign(rate[1:]) != np.sign(rate[:-1])]) + [s[-1]]
    w = [(("down" if rate[np.searchsorted(s, 0.5 * (a + b))] < 0 else "up") + f"stroke {int(0.5 * (a + b)) + 1}", a, b)
         for a, b in zip(cuts[:-1], cuts[1:]) if b - a > 0.05 and b <= s_end + 1e-9]
    w += [(f"cycle {c + 1}", float(c), float(c + 1)) for c in range(int(math.floor(s_end + 1e-9)))]
    return w


def omega(kin, s, u_ref):
    k = np.genfromtxt(kin, delimiter=",", names=True, skip_header=1)
    return np.radians(np.abs(np.interp(s, k["t_over_T"], k["positional_rate_deg_s"])))


def summary(o, w, kin, kind):
    a, b = w[1], w[2]
    m = (o["s"] > a) & (o["s"] <= b)
    if m.sum() < 3:
        return None
    Fz, Fx, Fpz = o["F"][m, 2].mean(), o["F"][m, 0].mean(), o["Fp"][m, 2].mean()
    r = dict(L=2 * Fz / MG, X=2 * Fx / MG, visc=1 - Fpz / Fz if Fz != 0 else float("nan"))
    if kind == "mid":
        q = 0.5 * RHO * omega(kin, o["s"][m], None) ** 2 * wing.stats()["S_r2sq"] * C_M ** 4
        r["CL"] = Fz / q.mean()
    return r


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--kin", required=True)
    ap.add_argument("--ff", required=True)
    ap.add_argument("--block", type=int)
    ap.add_argument("--of", action="append", default=[])
    ap.add_argument("--windows", choices=["mid", "half"], default="half")
    ap.add_argument("--csv", type=Path, help="write the table")
    a = ap.parse_args()
    runs = [("freeflight", load_ff(a.ff, a.block))] + [(Path(c).name, load_of(c)) for c in a.of]
    s_end = min(o["s"][-1] for _, o in runs)
    ws = windows(a.kin, a.windows, s_end)
    cols = ["L", "X", "visc"] + (["CL"] if a.windows == "mid" else [])
    names = {"L": "2Fz/Mg", "X": "2Fx/Mg", "visc": "visc.Fz", "CL": "C_L"}
    head = "window                t/T          " + " | ".join(
        f"{n[:18]:>18s} " + " ".join(f"{names[c]:>7s}" for c in cols) for n, _ in runs)
    print(head)
    table = []
    for w in ws:
        rs = [summary(o, w, a.kin, a.windows) for _, o in runs]
        if any(r is None for r in rs):
            continue
        line = f"{w[0]:20s} {w[1]:5.3f}-{w[2]:5.3f}  " + " | ".join(
            f"{'':18s} " + " ".join(f"{r[c]:7.3f}" for c in cols) for r in rs)
        if len(rs) > 1:
            line += "  | OF/ff L " + " ".join(f"{r['L'] / rs[0]['L']:.3f}" for r in rs[1:])
        print(line)
        table.append([w[0], w[1], w[2]] + [r[c] for r in rs for c in cols])
    if a.csv:
        hdr = "window,t_over_T_from,t_over_T_to," + ",".join(f"{n}_{c}" for n, _ in runs for c in cols)
        with open(a.csv, "w") as f:
            f.write("# one wing, no body: 2 F_z / Mg and 2 F_x / Mg (global axes; Mg = 9.414e-6 N), the viscous "
                    "share of F_z" + (", C_L = F_z / (0.5 rho Omega^2 S r2^2)" if a.windows == "mid" else "")
                    + "; single_wing.py\n" + hdr + "\n")
            for row in table:
                f.write(",".join([row[0], f"{row[1]:.4f}", f"{row[2]:.4f}"] + [f"{x:.5g}" for x in row[3:]]) + "\n")
        print(f"wrote {a.csv}")


if __name__ == "__main__":
    main()
