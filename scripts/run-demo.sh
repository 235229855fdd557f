#!/usr/bin/env bash
# The demonstration: installs what is missing, builds, and runs the default demo case.
# For now the demo validates the paper's fruit-fly hover Case 2 and prints its derived quantities
# (a dry run: the flow solver is not built yet); later versions run the coarse hover itself.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
scripts/install-deps.sh
scripts/build.sh
out=${OUTPUT:-$root/output/demo}
echo "== demo: cases/drosophila/case2.yaml (dry run) =="
mpiexec -n 1 "$root/build/bin/freeflight" cases/drosophila/case2.yaml --dry-run --output "$out"
echo "run-demo.sh: done; the resolved case is $out/case.resolved.yaml"
