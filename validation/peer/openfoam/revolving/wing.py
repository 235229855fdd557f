#!/usr/bin/python3
"""Maeda's fruit-fly wing as freeflight builds it (src/kinematics/geometry.cpp, src/grid/generators.cpp
fly_wing_shape): the Fourier outline in units of L_w, scaled so that its tip lies at the wing length R;
each span station an ellipse of semi-axes chord/2 (chordwise) and min(thickness, chord)/2 (normal),
thickness = wing.thickness L_w (0.02). Wing frame: x_w chordwise (leading edge +), y_w root to tip,
z_w = x_w x y_w, origin at the hinge, feathering axis x_w = z_w = 0.

All lengths in mean chords c_m. The OpenFOAM case uses the wing frame at zero angles as its mesh frame
(x_w = X vertical up, y_w = Y span, z_w = Z forward; see README.md).

  wing.py stl FILE        write the closed surface (ASCII STL, patch 'wing')
  wing.py stats           print area, r2, S r2^2 (the normalisation), extents
"""
import math
import sys

import numpy as np

# Maeda planform, FLUSI drosophila_maeda (shared/reference/drosophila.yaml, freeflight MaedaPlanform)
XC, YC, A0 = 0.0473, 0.702, 0.585432698694358
A = [0.113400475583443, -0.0862823485047213, -0.0346234482214816, 0.0237625254732323,
     0.00902498439287132, -0.0158926757445186, -0.00549384372979449, 0.0114928668063701,
     0.00431222381497978, -0.00951270119733201, -0.00484045133879639, 0.00706223174320460,
     0.00473736389439926, -0.00449539769983697, -0.00418487169011745, 0.00320520052884641,
     0.00355631891057573, -0.00183155403463614, -0.00191680264797099, 0.00144768631289857,
     0.00135580122365068, -0.000579638217642394, -0.000818378434108882, 0.000132570375969864,
     0.000683325977327827]
B = [0.0939265226506824, 0.0486063180327962, -0.0206591129298861, -0.0136085709392758,
     0.0118575265347540, 0.00604510770670991, -0.0110263907282936, -0.00636979352727611,
     0.00786779216718321, 0.00390493804324433, -0.00797763174406198, -0.00450123591642554,
     0.00445099872769504, 0.00387237248613979, -0.00305464314668877, -0.00398381251524846,
     0.00144450353105449, 0.00257445316700965, -0.00104247508055041, -0.00167946127380679,
     0.000577428923826108, 0.00114016779684690, -2.63209684213992e-05, -0.000753899380930065,
     -0.000294894042986087]

C_M = 0.80e-3          # m, mean chord (the case's reference length)
R_WING = 2.39e-3       # m, flier.wing_length
THICKNESS_LW = 0.02    # grid.blocks[wing].wing.thickness, in L_w


def radius(theta):
    s = (theta + math.pi) / (2 * math.pi)
    i = np.arange(1, len(A) + 1)
    w = 2 * math.pi * np.multiply.outer(np.atleast_1d(s), i)
    return 0.5 * A0 + (np.cos(w) * A).sum(-1) + (np.sin(w) * B).sum(-1)


def outline(n=20000):
    th = -math.pi + 2 * math.pi * np.arange(n) / n
    r = radius(th)
    return XC + r * np.cos(th), YC + r * np.sin(th)


OX, OY = outline()
TIP = OY.max()
UNIT = (R_WING / C_M) / TIP          # L_w in c_m (2.9905)


def section(y):
    """x_min, x_max of the outline at span y (L_w units), as PlanformSections::at."""
    x0, y0 = OX, OY
    x1, y1 = np.roll(OX, -1), np.roll(OY, -1)
    m = ((y0 - y) * (y1 - y) <= 0) & (y0 != y1)
    if not m.any():
        return None
    x = x0[m] + (y - y0[m]) / (y1[m] - y0[m]) * (x1[m] - x0[m])
    return x.min(), x.max()


def stations(n):
    ylo, yhi = OY.min(), OY.max()
    out = []
    for m in range(n + 1):
        u = 0.5 * (1 - math.cos(math.pi * m / n))
        y = ylo + (yhi - ylo) * u
        e = section(y)
        if e is None or m in (0, n):
            xm = XC if e is None else 0.5 * (e[0] + e[1])
            out.append((y, xm, 0.0, 0.0))
            continue
        chord = e[1] - e[0]
        out.append((y, 0.5 * (e[0] + e[1]), 0.5 * chord, 0.5 * min(THICKNESS_LW, chord)))
    return [(y * UNIT, c * UNIT, rn * UNIT, rb * UNIT) for y, c, rn, rb in out]


def stats(n=4000):
    """Strip integrals in c_m: area S, first and second moments about the hinge (the QS model's sum)."""
    ylo, yhi = OY.min(), OY.max()
    h = (yhi - ylo) / n
    S = M1 = M2 = 0.0
    for i in range(n):
        y = ylo + (i + 0.5) * h
        e = section(y)
        if e is None:
            continue
        c = (e[1] - e[0]) * UNIT
        yy, dy = y * UNIT, h * UNIT
        S += c * dy
        M1 += yy * c * dy
        M2 += yy * yy * c * dy
    return dict(S=S, r1=M1 / S, r2=math.sqrt(M2 / S), S_r2sq=M2, y_root=ylo * UNIT, y_tip=yhi * UNIT,
                x_le=OX.max() * UNIT, x_te=OX.min() * UNIT, unit=UNIT, thickness=THICKNESS_LW * UNIT)


def write_stl(path, n_span=160, n_round=48, rotate=None):
    """rotate: a 3x3 matrix applied to the wing coordinates (the pose at t = 0 of make_case.py --motion general)."""
    st = stations(n_span)
    # parameter around the ellipse; uniform in the angle as freeflight's grid (edges get dense points in z)
    th = 2 * math.pi * np.arange(n_round) / n_round
    rings = []
    for y, xc, rn, rb in st:
        rings.append(np.column_stack([xc + rn * np.cos(th), np.full(n_round, y), rb * np.sin(th)]))
    tris = []
    for k in range(len(rings) - 1):
        a, b = rings[k], rings[k + 1]
        for i in range(n_round):
            j = (i + 1) % n_round
            if k == 0:
                tris.append((a[0], b[i], b[j]))
            elif k == len(rings) - 2:
                tris.append((a[i], b[0], a[j]))
            else:
                tris.append((a[i], b[i], b[j]))
                tris.append((a[i], b[j], a[j]))
    # orient outward: the ring runs x -> z (counter-clockwise seen from -y); check with the divergence theorem
    vol = sum(np.dot(p, np.cross(q, r)) for p, q, r in tris) / 6.0
    if vol < 0:
        tris = [(p, r, q) for p, q, r in tris]
        vol = -vol
    if rotate is not None:
        R = np.asarray(rotate, dtype=float)
        tris = [(R @ p, R @ q, R @ r) for p, q, r in tris]
    with open(path, "w") as f:
        f.write("solid wing\n")
        for p, q, r in tris:
            nrm = np.cross(q - p, r - p)
            ln = np.linalg.norm(nrm)
            if ln < 1e-300:
                continue
            nrm /= ln
            f.write(f" facet normal {nrm[0]:.9e} {nrm[1]:.9e} {nrm[2]:.9e}\n  outer loop\n")
            for v in (p, q, r):
                f.write(f"   vertex {v[0]:.9e} {v[1]:.9e} {v[2]:.9e}\n")
            f.write("  endloop\n endfacet\n")
        f.write("endsolid wing\n")
    return vol, len(tris)


if __name__ == "__main__":
    if len(sys.argv) >= 2 and sys.argv[1] == "stats":
        for k, v in stats().items():
            print(f"{k} {v:.6f}")
    elif len(sys.argv) >= 3 and sys.argv[1] == "stl":
        vol, n = write_stl(sys.argv[2])
        print(f"wrote {sys.argv[2]}: {n} triangles, enclosed volume {vol:.6f} c_m^3")
    else:
        sys.exit(__doc__)
