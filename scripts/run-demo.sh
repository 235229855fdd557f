#!/usr/bin/env bash
# The demonstration: installs what is missing, builds, and runs the default demo.
# It
#   1. integrates the torque-free rigid body (the intermediate-axis flip) and prints its flips,
#   2. exports the wing kinematics of the paper's Case 1 and Case 2 and draws Figs. 4 and 5,
#   3. solves the lid-driven cavity at Re = 100 and compares it with Ghia et al. (about a minute),
#   4. runs the Taylor-Green vortex and Stokes' plate against their exact solutions (half a minute),
#      stopping and restarting Stokes' plate from a snapshot on the way,
#   5. runs the paper's tethered -> free-flight restart workflow without the fluid (a second),
#   6. runs the fly in the fluid on a coarse grid (8 steps per cycle: a software demonstration, not a
#      physical one), tethered for one cycle and then released from its snapshot (seconds),
#   7. runs the Taylor-Green vortex with an overset patch turning over the box (seconds),
#   8. validates the fruit-fly hover Case 2 and prints its derived quantities (u_ref, Re, k, memory),
#   9. runs the paper's chain (tethered, Case 1, Case 2 from its snapshot, Figs. 6-8) on the coarse grid
#      (half a minute; software, not physics) and on the quasi-steady model (seconds).
# The sphere at Re = 100 (2 minutes) and the fly's full tethered phase (hours) are left to the user:
#   build/bin/freeflight cases/validation/sphere_re100.yaml; build/bin/freeflight cases/drosophila/tethered.yaml
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
scripts/install-deps.sh
scripts/build.sh
ff="$root/build/bin/freeflight"
out=${OUTPUT:-$root/output/demo}

echo "== 1. torque-free rigid body: cases/verification/rigid_body_torque_free.yaml =="
mpiexec -n 1 "$ff" cases/verification/rigid_body_torque_free.yaml --output "$out/torque_free"
/usr/bin/python3 - "$out/torque_free/timeseries.csv" <<'PY'
import sys, numpy as np
d = np.genfromtxt(sys.argv[1], delimiter=",", names=True, skip_header=1)
s = np.sign(d["Wy"]); flips = d["t"][1:][s[1:] != s[:-1]]
print(f"Wy changed sign at t = {', '.join(f'{t:.2f}' for t in flips)} s (half period {np.diff(flips).mean():.3f} s)")
PY

echo "== 2. wing kinematics of Case 1 and Case 2 (paper Figs. 4 and 5) =="
mpiexec -n 1 "$ff" kinematics cases/drosophila/case1.yaml --output "$out/kinematics_case1" --quiet
mpiexec -n 1 "$ff" kinematics cases/drosophila/case2.yaml --output "$out/kinematics_case2" --quiet
/usr/bin/python3 scripts/plot_kinematics.py "$out/kinematics_case1/kinematics.csv" \
  "$out/kinematics_case2/kinematics.csv" --labels "Case 1" "Case 2" --out "$out/figures"

echo "== 3. lid-driven cavity, Re = 100, 65 x 65: cases/validation/cavity.yaml =="
mpiexec -n 1 "$ff" cases/validation/cavity.yaml --output "$out/cavity" --log-level warn
/usr/bin/python3 scripts/plot_cavity.py "$out/cavity" --out "$out/figures/cavity.png"

/usr/bin/python3 scripts/plot_snapshot.py "$out/cavity"/snapshots/snapshot_*.h5 --field vorticity_z --arrows \
  --out "$out/figures/cavity_vorticity.png"

echo "== 4. Taylor-Green vortex and Stokes' plate (with a restart) =="
mpiexec -n 1 "$ff" cases/validation/taylor_green.yaml --output "$out/taylor_green" --log-level warn
/usr/bin/python3 scripts/plot_validation.py taylor_green "$out/taylor_green" --out "$out/figures/taylor_green.png"
rm -rf "$out/stokes_plate"
mpiexec -n 1 "$ff" cases/validation/stokes_plate.yaml --output "$out/stokes_plate" --log-level warn \
  --set time.steps=600 --set output.snapshots.every_steps=600
mpiexec -n 2 "$ff" cases/validation/stokes_plate.yaml --output "$out/stokes_plate" --log-level warn \
  --restart "$out/stokes_plate/snapshots/snapshot_00000600.h5"
echo "(steps 1-600 on 1 rank, then restarted from the step-600 snapshot on 2 ranks to step 1200)"
/usr/bin/python3 scripts/plot_validation.py stokes "$out/stokes_plate" --out "$out/figures/stokes.png"

echo "== 5. tethered to t/T = 5, then Case 1 from the t/T = 5 snapshot (no fluid in this version) =="
mpiexec -n 1 "$ff" cases/drosophila/tethered.yaml --output "$out/tethered" --set dynamics.aerodynamics=none --quiet
mpiexec -n 1 "$ff" cases/drosophila/case1.yaml --output "$out/case1" --set dynamics.aerodynamics=none \
  --restart "$out/tethered/snapshots/snapshot_00002000.h5" 2>&1 | grep -E "restart|phase=|done"

echo "== 6. the fly in the fluid, coarse: one tethered cycle, then free flight from its snapshot =="
coarse=(--set time.steps_per_cycle=8 --set flow.max_subiterations=5 --set 'grid.blocks[0].dims=[25,30,21]'
        --set 'grid.blocks[1].dims=[17,17,7]' --set 'grid.blocks[2].dims=[17,19,9]' --set 'grid.blocks[3].dims=[17,19,9]'
        --set output.snapshots.every_steps=8)
mpiexec -n 1 "$ff" cases/drosophila/tethered.yaml --output "$out/fly_tethered" "${coarse[@]}" \
  --set 'phases=[{name: tethered, mode: tethered, until_cycle: 1}]' 2>&1 | grep -E "overset:|snapshot written"
mpiexec -n 1 "$ff" cases/drosophila/tethered.yaml --output "$out/fly_free" "${coarse[@]}" --set time.steps=16 \
  --set 'phases=[{name: tethered, mode: tethered, until_cycle: 1}, {name: free, mode: free, until_cycle: 2}]' \
  --restart "$out/fly_tethered/snapshots/snapshot_00000008.h5" 2>&1 | grep -E "restart from|phase=|done"

echo "== 7. Taylor-Green with an overset patch turning over the box =="
mpiexec -n 1 "$ff" cases/validation/taylor_green_overset.yaml --output "$out/taylor_green_overset" --quiet \
  --set 'grid.blocks[1].motion.angular_velocity=[0,0,0.5]' --set flow.max_subiterations=30
/usr/bin/python3 scripts/plot_validation.py taylor_green_line "$out/taylor_green_overset" \
  --out "$out/figures/taylor_green_overset.png"

echo "== 8. fruit-fly hover Case 2: validate and print derived quantities (dry run) =="
mpiexec -n 1 "$ff" cases/drosophila/case2.yaml --dry-run --output "$out/case2"
echo "== 9. the paper's chain: tethered -> Case 1 and Case 2 -> Figs. 6-8 (coarse grid; the quasi-steady model) =="
scripts/run-paper.sh --coarse --out "$out/paper_coarse" 2>&1 | grep -E "run-paper|Case [12]:|plot_paper"
scripts/run-paper.sh --model quasi_steady --out "$out/paper_model" 2>&1 | grep -E "run-paper|Case [12]:|plot_paper"
echo "run-demo.sh: done; outputs in $out"
