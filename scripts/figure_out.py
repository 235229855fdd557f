"""Where the plot scripts write (shared by plot_snapshot, plot_validation, plot_kinematics): `--out` is a
file for one figure and a folder for several; a folder is one that exists or is written with a trailing
slash. Without `--out` a figure goes beside its data, never into the current folder unasked."""
import os
import sys


def figure_path(script, out, name, default_dir):
    """The file of one figure called `name`: `out` itself, `out`/`name` when `out` is a folder, or
    `default_dir`/`name` without `out`. Folders on the way are created."""
    if not out:
        path = os.path.join(default_dir, name)
    elif out.endswith(os.sep) or os.path.isdir(out):
        path = os.path.join(out, name)
    else:
        if not out.lower().endswith(".png"):
            sys.exit(f"{script}: --out {out}: give a .png file, or a folder (existing, or ending with '/')")
        path = out
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    return path


def figure_folder(script, out, default_dir):
    """The folder of several figures: `out` (created), or `default_dir` without it; a .png name is refused."""
    folder = out or default_dir
    if folder.lower().endswith(".png"):
        sys.exit(f"{script}: --out {out}: this draws several figures, so --out is a folder")
    os.makedirs(folder, exist_ok=True)
    return folder
