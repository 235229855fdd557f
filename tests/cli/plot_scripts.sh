#!/usr/bin/env bash
# The plot scripts' --out (issue 15 item 8): a file for one figure, a folder for several, beside the data
# without --out (never the current folder), a .png refused where several figures are drawn; the README's
# glob of snapshots works; and the analysis scripts' printed lines (control_volume.py checked on the sphere).
# plot_scripts.sh BUILD_DIR SOURCE_DIR SCRATCH
set -euo pipefail
bin=$1/bin/freeflight; src=$2; tmp=$3
rm -rf "$tmp"; mkdir -p "$tmp/cwd"; cd "$tmp/cwd"
py=/usr/bin/python3
fail() { echo "plot_scripts.sh: $*" >&2; exit 1; }

"$bin" "$src/cases/validation/taylor_green.yaml" --output "$tmp/tg" --quiet \
  --set time.steps=2 --set output.snapshots.every_steps=1 >/dev/null
snaps=("$tmp"/tg/snapshots/snapshot_*.h5)
[ ${#snaps[@]} -ge 2 ] || fail "expected two snapshots, found ${#snaps[@]}"
$py "$src/scripts/plot_snapshot.py" "${snaps[@]}" >/dev/null                  # each beside its snapshot
for s in "${snaps[@]}"; do [ -f "${s%.h5}.png" ] || fail "no ${s%.h5}.png"; done
$py "$src/scripts/plot_snapshot.py" "${snaps[@]}" --out "$tmp/frames/" >/dev/null
[ "$(ls "$tmp/frames" | wc -l)" -eq ${#snaps[@]} ] || fail "frames/ does not hold one PNG per snapshot"
$py "$src/scripts/plot_snapshot.py" "${snaps[0]}" --out "$tmp/one.png" >/dev/null
[ -f "$tmp/one.png" ] || fail "no one.png"
$py "$src/scripts/plot_snapshot.py" "${snaps[0]}" --out "$tmp/frames" | grep -q "frames/snapshot_" || fail "a folder --out"
if $py "$src/scripts/plot_snapshot.py" "${snaps[@]}" --out "$tmp/x.png" 2>/dev/null; then fail "a .png for several"; fi

"$bin" kinematics "$src/cases/drosophila/case1.yaml" --output "$tmp/k1" --quiet >/dev/null
$py "$src/scripts/plot_kinematics.py" "$tmp/k1/kinematics.csv" >/dev/null
[ -f "$tmp/k1/kinematics_fig4.png" ] && [ -f "$tmp/k1/kinematics_fig5.png" ] || fail "kinematics figures not beside the CSV"
if $py "$src/scripts/plot_kinematics.py" "$tmp/k1/kinematics.csv" --out "$tmp/k.png" 2>/dev/null; then fail "kinematics: a .png"; fi

$py "$src/scripts/plot_validation.py" taylor_green "$tmp/tg" --out "$tmp/figs/" >/dev/null
[ -f "$tmp/figs/taylor_green.png" ] || fail "plot_validation: no figs/taylor_green.png"
"$bin" "$src/cases/drosophila/tethered.yaml" --output "$tmp/qs" --quiet --set dynamics.aerodynamics=quasi_steady \
  --set 'phases[0].until_cycle=2' >/dev/null
means=$($py "$src/scripts/compare_forces.py" "$tmp/qs" "$tmp/qs" --labels a b --cycle 2)
grep -q "a cycle 2: Fz = " <<<"$means" || fail "compare_forces: no cycle means"
[ -f "$tmp/qs/compare_forces.png" ] || fail "compare_forces: no PNG beside the first run"
if $py "$src/scripts/compare_forces.py" "$tmp/qs" --cycle 9 2>/dev/null; then fail "compare_forces: a cycle with no rows"; fi
# plot_validation.py sphere compares with the standard drag curve at the case's own Reynolds number.
"$bin" "$src/cases/validation/sphere_re100_coarse.yaml" --output "$tmp/sphere200" --quiet --set fluid.reynolds=200 \
  --set flow.steady_max_iterations=3 >/dev/null
cd_line=$($py "$src/scripts/plot_validation.py" sphere "$tmp/sphere200")
grep -q "Re = 200: C_D = .*(Clift, Grace & Weber 0.7756" <<<"$cd_line" || fail "plot_validation sphere: $cd_line"
[ -f "$tmp/sphere200/sphere.png" ] || fail "plot_validation sphere: no PNG beside the run"

# calibrate_qs.py recovers the factors of a model run standing in for the CFD (the model is linear in them).
"$bin" "$src/cases/drosophila/tethered.yaml" --output "$tmp/qs_cal" --quiet --set dynamics.aerodynamics=quasi_steady \
  --set 'phases[0].until_cycle=2' --set dynamics.quasi_steady.lift_factor=0.5 --set dynamics.quasi_steady.drag_factor=0.8 >/dev/null
fit=$($py "$src/scripts/calibrate_qs.py" "$src/cases/drosophila/tethered.yaml" "$tmp/qs_cal" --cycle 2 --binary "$bin")
grep -q "lift_factor = 0.5000, drag_factor = 0.8000" <<<"$fit" || fail "calibrate_qs: $fit"
# revolving_wing.py on the revolving-wing case, coarse (a software check of the pair of runs and the line it
# prints, not physics: these grids at T/40 give about twice the shipped case's coefficients): the CFD on the
# demonstration grids, the model with its translational terms alone.
coarse=(--set time.steps_per_cycle=40 --set time.steps=20 --set flow.max_subiterations=10
        --set 'grid.blocks[0].dims=[25,30,21]' --set 'grid.blocks[1].dims=[17,17,7]'
        --set 'grid.blocks[2].dims=[17,19,9]' --set 'grid.blocks[3].dims=[17,19,9]')
"$bin" "$src/cases/validation/revolving_wing.yaml" --output "$tmp/rw" --quiet "${coarse[@]}" >/dev/null
"$bin" "$src/cases/validation/revolving_wing.yaml" --output "$tmp/rw_qs" --quiet --set time.steps_per_cycle=40 \
  --set time.steps=20 --set dynamics.aerodynamics=quasi_steady --set dynamics.quasi_steady.rotational=false \
  --set dynamics.quasi_steady.added_mass=false >/dev/null
rw=$($py "$src/scripts/revolving_wing.py" "$tmp/rw" "$tmp/rw_qs")
rw=$(grep "^revolving_wing " <<<"$rw" || true)
grep -Eq "^revolving_wing alpha_deg=45 window=0.15-0.35 C_L=[0-9.]+ C_L_dickinson=1.8046 C_D=[0-9.]+ C_D_dickinson=1.7037 lift_ratio=[0-9.]+ drag_ratio=[0-9.]+ steps=9$" <<<"$rw" \
  || fail "revolving_wing: $rw"
[ -f "$tmp/rw/revolving_wing.png" ] || fail "revolving_wing: no PNG beside the CFD run"
$py "$src/scripts/revolving_wing.py" "$tmp/rw" "$tmp/rw_qs" --out "$tmp/rwfig/" --csv "$tmp/rw/cl.csv" >/dev/null
[ -f "$tmp/rwfig/revolving_wing.png" ] && [ -f "$tmp/rw/cl.csv" ] || fail "revolving_wing: --out folder or --csv"
if $py "$src/scripts/revolving_wing.py" "$tmp/rw_qs" "$tmp/rw_qs" 2>/dev/null; then fail "revolving_wing: a model run as the CFD"; fi
# control_volume.py on the coarse sphere, converged: the momentum theorem on a box round it gives its drag
# within 13% (measured +10.5%, the overset interface losing 0.030 of volume inside; docs/overset.md). It was
# +8.1% until the viscous coefficients took the face's own cell (flow.viscous_volume: face, 25 Dec 2026): the
# wall's drag fell from C_D 1.133 to 1.112, towards the standard curve's 1.087; the box's balance stayed at 0.482.
"$bin" "$src/cases/validation/sphere_re100_coarse.yaml" --output "$tmp/sphere" --quiet >/dev/null
cv=$($py "$src/scripts/control_volume.py" "$tmp"/sphere/snapshots/snapshot_*.h5 --box -2.5 -2.5 -2.5 2.5 2.5 2.5)
$py - "$cv" "$tmp/sphere/forces.csv" <<'PY' || fail "control_volume: $cv"
import re, sys
line, forces = sys.argv[1], open(sys.argv[2]).read().strip().splitlines()
flux = float(re.search(r'volume_flux_out=(\S+)', line).group(1)); fx = float(re.search(r' Fx=(\S+)', line).group(1))
wall = float(forces[-1].split(',')[3])
sys.exit(0 if abs(fx - wall) < 0.13 * wall and abs(flux) < 0.05 else 1)
PY
# ... and plot_validation.py finds its separation angle within 3 deg of Johnson & Patel's 127 (measured 126.9).
sep=$($py "$src/scripts/plot_validation.py" sphere "$tmp/sphere" | grep "separation angle" || true)
$py -c "import re,sys; a=float(re.search(r'angle ([0-9.]+) deg', sys.argv[1]).group(1)); sys.exit(abs(a-127)>3)" "$sep" \
  || fail "plot_validation sphere: separation angle: $sep"
if $py "$src/scripts/control_volume.py" "$tmp"/sphere/snapshots/snapshot_*.h5 --box 1 0 0 0 1 1 2>/dev/null; then
  fail "control_volume: an empty box"; fi
# plot_paper.py from the committed reduced series: the numbers docs/results.md quotes for Case 1 at t/T = 10.
line=$($py "$src/scripts/plot_paper.py" --case1 "$src/docs/results/case1.csv" --out "$tmp/paper/" 2>/dev/null | grep "^Case 1:")
echo "$line" | grep -q "x = -0.009 c_m, z = -1.607 c_m, pitch change -20.66 deg" || fail "plot_paper from case1.csv: $line"
[ -f "$tmp/paper/paper_fig6.png" ] && [ -f "$tmp/paper/paper_fig7.png" ] || fail "plot_paper: no Figs. 6-7 from case1.csv"
# ... and a controlled run (the hover controller on the model, cycles 6-8): its decisions as paper_control.png. From the
# shipped CFD trim row (163.31 deg, where the model lifts 1.77 W) the first decision is cut to the stroke's forward
# bound of 80 deg (control.stroke_extremes_deg): 7.35 + 145.31 / 2.
"$bin" "$src/cases/drosophila/case1.yaml" --output "$tmp/qsc" --quiet --set dynamics.aerodynamics=quasi_steady \
  --set control.mode=lqr --set 'phases=[{name: tethered, mode: tethered, until_cycle: 5}, {name: free, mode: free, until_cycle: 8}]' >/dev/null
ctl=$($py "$src/scripts/plot_paper.py" --controlled "$tmp/qsc" --out "$tmp/paperc/" 2>/dev/null)
grep -q "^control: cycle 6: \[145.31, 7.35, 46.83\] deg (limited)" <<<"$ctl" || fail "plot_paper --controlled: $ctl"
[ -f "$tmp/paperc/paper_control.png" ] && [ -f "$tmp/paperc/paper_controlled.csv" ] || fail "plot_paper: no control figure or series"
if $py "$src/scripts/plot_paper.py" --case1 "$src/README.md" --out "$tmp/paper/" 2>/dev/null; then fail "plot_paper: README as a series"; fi
# plot_validation.py sphere_wake on a made-up shedding wake (C_L 0.069 + 0.015 sin(2 pi 0.137 t), C_D 0.656,
# Re = 300, t to 200 D/U): the Strouhal number within 1% and the means within 0.5%; a steady wake says so.
mkdir -p "$tmp/wake" "$tmp/steady"
printf 'fluid:\n  reynolds: 300\n' | tee "$tmp/wake/case.resolved.yaml" > "$tmp/steady/case.resolved.yaml"
$py - "$tmp/wake/forces.csv" "$tmp/steady/forces.csv" <<'PY'
import math, sys
q = 0.5 * math.pi / 4
for path, amp in zip(sys.argv[1:], (0.015, 0.0)):
    with open(path, "w") as f:
        f.write("# made up\nstep,t,block,Fx,Fy,Fz,Fpx,Fpy,Fpz,Mx,My,Mz,area\n")
        for i in range(4000):
            t = 0.05 * i
            cd = 0.656 + 0.002 * math.sin(2 * math.pi * 0.274 * t)
            cl = 0.069 + amp * math.sin(2 * math.pi * 0.137 * t + 0.3)
            f.write(f"{i},{t},1,{cd * q},{0.3 * cl * q},{0.954 * cl * q},0,0,0,0,0,0,3.14\n")
PY
wake=$($py "$src/scripts/plot_validation.py" sphere_wake "$tmp/wake" --series "$tmp/wake/series.csv")
$py -c "
import re, sys
s = sys.argv[1]
st = float(re.search(r'Strouhal number ([0-9.]+)', s).group(1)); cd = float(re.search(r'mean C_D ([0-9.]+)', s).group(1))
cl = float(re.search(r'mean lift ([0-9.]+)', s).group(1))
sys.exit(abs(st / 0.137 - 1) > 0.01 or abs(cd / 0.656 - 1) > 0.005 or abs(cl / 0.069 - 1) > 0.005)" "$wake" \
  || fail "plot_validation sphere_wake: $wake"
[ "$(grep -c . "$tmp/wake/series.csv")" -le 502 ] || fail "sphere_wake: --series longer than 500 rows"
steady=$($py "$src/scripts/plot_validation.py" sphere_wake "$tmp/steady")
grep -q "no shedding" <<<"$steady" || fail "sphere_wake: a steady wake: $steady"
# plot_validation.py settling on a made-up fall: 0.97 times the measured E4 velocity (tests/validation/data) at the
# measurement's own heights (integrated back from the impact): the largest velocity 0.97 x 0.12315 is -2.9% of the
# measured plateau (0.1230, the mean over t = 0.75-1.06 s), v(t) 2-3.5% RMS off, the approach to the floor as measured.
mkdir -p "$tmp/settle"
printf 'solid:\n  diameter: 0.015\nfluid:\n  density: 960\n' > "$tmp/settle/case.resolved.yaml"
$py - "$src/tests/validation/data/ten_cate2002_e4_velocity.csv" "$tmp/settle/timeseries.csv" <<'PY'
import sys
import numpy as np
e = np.genfromtxt(sys.argv[1], delimiter=",", names=True, skip_header=1)
t = np.arange(0.0, 1.16, 0.004)
v = 0.97 * np.interp(t, e["t"], e["v"])
fallen = np.concatenate([[0.0], np.cumsum(0.5 * (e["v"][1:] + e["v"][:-1]) * np.diff(e["t"]))])
z = 0.0075 + np.interp(t, e["t"], fallen[-1] - fallen)
cols = "step,t,t_over_T,X,Y,Z,Vx,Vy,Vz,e0,e1,e2,e3,Wx,Wy,Wz"
with open(sys.argv[2], "w") as f:
    f.write("# made up\n" + cols + "\n")
    for i in range(len(t)):
        f.write(f"{i},{t[i]},{t[i]},0,0,{z[i]},0,0,{-v[i]},1,0,0,0,0,0,0\n")
PY
settle=$($py "$src/scripts/plot_validation.py" settling "$tmp/settle")
grep -q "measured 0.1230 m/s: -2.9%" <<<"$settle" || fail "plot_validation settling: $settle"
$py -c "
import re, sys
s = sys.argv[1]
rms = float(re.search(r'RMS [0-9.]+ m/s \(([0-9.]+)%\)', s).group(1))
ours, theirs = map(float, re.search(r'gap of 0.6 D the velocity is ([-+0-9.]+)% of its largest \(measured ([-+0-9.]+)%\)', s).groups())
sys.exit(not (2.0 < rms < 3.5) or abs(ours - theirs) > 0.3)" "$settle" || fail "plot_validation settling: $settle"
[ -f "$tmp/settle/settling.png" ] || fail "settling: no figure beside the data"
[ -z "$(ls -A "$tmp/cwd")" ] || fail "something was written into the current folder: $(ls "$tmp/cwd")"
echo "plot_scripts.sh: all forms of --out as documented"
