#!/usr/bin/python3
"""Draws a slice of a freeflight snapshot to PNG (h5py + matplotlib).

  scripts/plot_snapshot.py output/cavity/snapshots/snapshot_00003737.h5
  scripts/plot_snapshot.py SNAPSHOT --field vorticity_z --axis k --index 0 --out slice.png
  scripts/plot_snapshot.py output/cavity/snapshots/snapshot_*.h5 --out frames/   # one PNG per snapshot
  scripts/plot_snapshot.py SNAPSHOT --list            # what the snapshot holds

One snapshot: --out is the PNG file (or a folder to put SNAPSHOT.png in); several: --out is a folder.
Without --out each PNG goes beside its snapshot.

The slice is a grid plane (i, j or k = index, 0-based) of one block, coloured by a field (p, u, v, w,
vorticity_x/y/z, iblank, or `speed` = |u|), drawn in physical coordinates: the two coordinates that vary
most on the plane are the axes. Velocity arrows are added with --arrows.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

try:
    import h5py  # noqa: E402
except ImportError:
    sys.exit("plot_snapshot.py: needs h5py (Debian: apt-get install python3-h5py)")


from figure_out import figure_folder, figure_path  # noqa: E402


def fail(msg):
    sys.exit(f"plot_snapshot.py: {msg}")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("snapshot", nargs="+", help="snapshot_*.h5 files (one PNG each)")
    p.add_argument("--block", help="block name (default: the first)")
    p.add_argument("--field", default="speed", help="dataset to colour by, or `speed` (default)")
    p.add_argument("--axis", default="k", choices=["i", "j", "k"], help="normal of the slice (default k)")
    p.add_argument("--index", type=int, help="plane index, 0-based (default: the middle)")
    p.add_argument("--arrows", action="store_true", help="add in-plane velocity arrows")
    p.add_argument("--list", action="store_true", help="print the snapshot's header and datasets, then stop")
    p.add_argument("--out", help="PNG file for one snapshot, folder for several (default: beside each snapshot)")
    a = p.parse_args()
    many = len(a.snapshot) > 1
    folder = figure_folder("plot_snapshot.py", a.out, ".") if many and a.out else None
    for snapshot in a.snapshot:
        name = os.path.splitext(os.path.basename(snapshot))[0] + ".png"
        if a.list:
            out = None
        elif many:
            out = os.path.join(folder or os.path.dirname(snapshot) or ".", name)
        else:
            out = figure_path("plot_snapshot.py", a.out, name, os.path.dirname(snapshot) or ".")
        draw(snapshot, a, out)


def draw(snapshot, a, out):
    """One snapshot's slice to `out` (or its --list)."""
    try:
        f = h5py.File(snapshot, "r")
    except OSError as e:
        fail(f"cannot open {snapshot}: {e}")
    fmt = f.attrs.get("format")
    fmt = fmt.decode() if isinstance(fmt, bytes) else fmt
    if fmt != "freeflight snapshot":
        fail(f"{snapshot} is not a freeflight snapshot (format attribute: {fmt!r})")
    if a.list:
        for k in ["code_version", "case_name", "case_type", "step", "time", "dt", "cycle", "phase", "time_levels",
                  "ranks", "blocks"]:
            v = f.attrs.get(k)
            print(f"{k:12s} {v.decode() if isinstance(v, bytes) else v}")

        def show(name, obj):
            if isinstance(obj, h5py.Dataset):
                u = obj.attrs.get("units", b"")
                print(f"  /{name:40s} {str(obj.shape):18s} {u.decode() if isinstance(u, bytes) else u}")

        f.visititems(show)
        return
    if "blocks" not in f:
        fail(f"{snapshot} holds no flow blocks (a run without a fluid); try --list")
    names = list(f["blocks"].keys())
    name = a.block or names[0]
    if name not in f["blocks"]:
        fail(f"no block '{name}' (the snapshot has: {', '.join(names)})")
    b = f["blocks"][name]
    x, y, z = (b[c][()] for c in ("x", "y", "z"))  # arrays [k][j][i]
    if a.field == "speed":
        data = np.sqrt(b["u"][()] ** 2 + b["v"][()] ** 2 + b["w"][()] ** 2)
        units = "u_ref"
    elif a.field in b:
        data = b[a.field][()].astype(float)
        u = b[a.field].attrs.get("units", b"")
        units = u.decode() if isinstance(u, bytes) else u
    else:
        fail(f"block '{name}' has no field '{a.field}' (it has: {', '.join(b.keys())})")
    ax_index = {"k": 0, "j": 1, "i": 2}[a.axis]
    n = data.shape[ax_index]
    index = n // 2 if a.index is None else a.index
    if not 0 <= index < n:
        fail(f"--index {index} is outside 0..{n - 1} along {a.axis}")

    def plane(arr):
        return np.take(arr, index, axis=ax_index)

    coords = {"x": plane(x), "y": plane(y), "z": plane(z)}
    spread = sorted(coords, key=lambda c: -np.ptp(coords[c]))
    h, v = spread[0], spread[1]
    if h > v:  # keep x before y before z on the axes
        h, v = v, h
    fig, ax = plt.subplots(figsize=(6.5, 5.5))
    m = ax.pcolormesh(coords[h], coords[v], plane(data), shading="gouraud", cmap="viridis")
    fig.colorbar(m, ax=ax, label=f"{a.field} [{units}]")
    if a.arrows:
        comp = {"x": "u", "y": "v", "z": "w"}
        step = max(1, max(plane(data).shape) // 24)
        ax.quiver(coords[h][::step, ::step], coords[v][::step, ::step], plane(b[comp[h]][()])[::step, ::step],
                  plane(b[comp[v]][()])[::step, ::step], color="white", width=0.003)
    t = f.attrs.get("time")
    ax.set_xlabel(f"{h} [L_ref]")
    ax.set_ylabel(f"{v} [L_ref]")
    ax.set_aspect("equal")
    ax.set_title(f"{os.path.basename(snapshot)}: block {name}, {a.axis} = {index}, t = {t:.6g}")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)
    print(f"plot_snapshot.py: wrote {out}")


if __name__ == "__main__":
    main()
