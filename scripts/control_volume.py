#!/usr/bin/python3
"""Control-volume balance of a Cartesian block of freeflight snapshots (docs/overset.md, "Conservation").

For an axis-aligned box whose faces lie in the block's solved points, prints per snapshot the net volume
flux out of the box and the force that the momentum theorem gives on what is inside,

    F = -oint (p n + u (u.n) - tau.n) dA,   tau = nu (grad u + grad u^T),  nu = 1 / Re,

non-dimensional like the snapshot (rho u_ref^2 L_ref^2), and with several snapshots their means. The
time-derivative term of the box's momentum is left out: the balance holds for a steady flow, and for a
periodic one as the mean over snapshots evenly spaced over whole periods. A conservative discretisation
gives a zero volume flux and the wall force of the solids inside (forces.csv); an overset interface that
loses or makes mass inside the box shows in both.

  control_volume.py SNAPSHOT... --box XMIN YMIN ZMIN XMAX YMAX ZMAX [--block NAME] [--reynolds RE]

The faces are moved to the nearest grid planes (printed). --block defaults to the first block; --reynolds
to the case's fluid.reynolds (flow cases; a flier's Re is in its log, 'Reynolds number Re = ...').
"""
import argparse
import re
import sys

import h5py
import numpy as np


def reynolds_of(f):
    text = f.attrs['case_yaml']
    text = text.decode() if isinstance(text, bytes) else str(text)
    m = re.search(r'^fluid:\s*\n(?:[ \t]+.*\n)*?[ \t]+reynolds:\s*([0-9.eE+-]+)', text, re.M)
    return float(m.group(1)) if m else None


def balance(path, box, block, reynolds):
    with h5py.File(path, 'r') as f:
        name = block or next(iter(f['blocks']))
        if name not in f['blocks']:
            sys.exit(f"control_volume.py: {path} has no block '{name}' (it has {', '.join(f['blocks'])})")
        re_ = reynolds if reynolds else reynolds_of(f)
        if not re_:
            sys.exit('control_volume.py: the case has no fluid.reynolds; give --reynolds')
        b = f['blocks/' + name]
        X = [b['x'][0, 0, :], b['y'][0, :, 0], b['z'][:, 0, 0]]
        U = [b[c][...].transpose(2, 1, 0) for c in 'uvw']
        P = b['p'][...].transpose(2, 1, 0)
        ib = b['iblank'][...].transpose(2, 1, 0)
    nu = 1.0 / re_
    lo, hi = box[:3], box[3:]
    idx = [(int(np.argmin(abs(X[d] - lo[d]))), int(np.argmin(abs(X[d] - hi[d])))) for d in range(3)]
    for d in range(3):
        if idx[d][1] - idx[d][0] < 2:
            sys.exit(f"control_volume.py: the box is less than two cells wide along {'xyz'[d]}")
    grad = [[np.gradient(U[a], X[c], axis=c) for c in range(3)] for a in range(3)]  # du_a / dx_c
    flux, force, worst = 0.0, np.zeros(3), 1
    for d in range(3):
        e, g = [c for c in range(3) if c != d]
        for side, sign in ((0, -1.0), (1, 1.0)):
            sl = [slice(idx[c][0], idx[c][1] + 1) for c in range(3)]
            sl[d] = idx[d][side]
            sl = tuple(sl)
            worst = min(worst, int(ib[sl].min()))

            def integral(q):
                return np.trapz(np.trapz(q, X[g][idx[g][0]:idx[g][1] + 1], axis=1), X[e][idx[e][0]:idx[e][1] + 1])

            un = sign * U[d][sl]
            flux += integral(un)
            for a in range(3):
                stress = nu * (grad[a][d][sl] + grad[d][a][sl]) * sign
                force[a] -= integral(U[a][sl] * un - stress + (sign * P[sl] if a == d else 0.0))
    faces = [(float(X[d][idx[d][0]]), float(X[d][idx[d][1]])) for d in range(3)]
    return name, faces, flux, force, worst


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('snapshots', nargs='+')
    ap.add_argument('--box', nargs=6, type=float, required=True, metavar=('XMIN', 'YMIN', 'ZMIN', 'XMAX', 'YMAX', 'ZMAX'))
    ap.add_argument('--block')
    ap.add_argument('--reynolds', type=float)
    a = ap.parse_args()
    if any(a.box[d] >= a.box[d + 3] for d in range(3)):
        sys.exit('control_volume.py: --box needs XMIN < XMAX, YMIN < YMAX, ZMIN < ZMAX')
    rows = []
    for s in a.snapshots:
        name, faces, flux, force, worst = balance(s, a.box, a.block, a.reynolds)
        if worst < 1:
            print(f'control_volume.py: warning: {s}: a face of the box crosses points that are not solved '
                  f'(iblank {worst}); move it into the block\'s field points', file=sys.stderr)
        rows.append((flux, *force))
        print(f'control_volume {s} block={name} box=[{faces[0][0]:.4g},{faces[0][1]:.4g}]x[{faces[1][0]:.4g},'
              f'{faces[1][1]:.4g}]x[{faces[2][0]:.4g},{faces[2][1]:.4g}] volume_flux_out={flux:.6g} '
              f'Fx={force[0]:.6g} Fy={force[1]:.6g} Fz={force[2]:.6g}')
    if len(rows) > 1:
        m = np.mean(rows, axis=0)
        print(f'control_volume mean of {len(rows)} snapshots: volume_flux_out={m[0]:.6g} Fx={m[1]:.6g} Fy={m[2]:.6g} Fz={m[3]:.6g}')


if __name__ == '__main__':
    main()
