#!/bin/bash
# Remake the kinematics inputs of the peer runs with freeflight (they are not stored: 1.5 MB of CSV).
#   revolving/inputs/make_inputs.sh [FREEFLIGHT]    (from validation/peer/openfoam; FREEFLIGHT defaults to build/bin/freeflight)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd); root=$(cd "$here/../../../../.." && pwd)
ff=${1:-$root/build/bin/freeflight}; tmp=$(mktemp -d)
rev=$root/cases/validation/revolving_wing.yaml
# the first half-stroke and two cycles of revolving_wing.yaml at T/4000 (the body oscillation of the case
# before 25 Dec 2026 is in the 'project' runs: --set flier.tethered_body=oscillating)
"$ff" kinematics "$rev" --set time.steps_per_cycle=4000 --set flier.tethered_body=oscillating --output "$tmp/half" -q
cp "$tmp/half/kinematics.csv" "$here/kinematics_half.csv"
"$ff" kinematics "$rev" --set time.steps_per_cycle=4000 --set flier.tethered_body=oscillating \
  --set 'kinematics.schedule[0].cycles=[1,2]' --set 'phases[0].until_cycle=2' --output "$tmp/two" -q
cp "$tmp/two/kinematics.csv" "$here/kinematics_2cycles.csv"
# four cycles, the hinge fixed (the 'clean' runs of 25 Dec 2026)
"$ff" kinematics "$rev" --set time.steps_per_cycle=4000 --set 'kinematics.schedule[0].cycles=[1,4]' \
  --set 'phases[0].until_cycle=4' --output "$tmp/four" -q
cp "$tmp/four/kinematics.csv" "$here/kinematics_4cycles.csv"
# the paper's hover kinematics (Table 3's row 132.5 / 8 / 50), five cycles, the body fixed
"$ff" kinematics "$root/cases/drosophila/tethered.yaml" --set time.steps_per_cycle=4000 \
  --set 'kinematics.schedule[0]={cycles: [1, 5], amplitude: 132.5, mean_positional: 8.0, aspa: 50.0}' \
  --output "$tmp/hover" -q
cp "$tmp/hover/kinematics.csv" "$here/kinematics_hover5.csv"
rm -rf "$tmp"
echo "wrote $here/kinematics_{half,2cycles,4cycles,hover5}.csv"
