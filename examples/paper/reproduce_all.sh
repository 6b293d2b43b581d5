#!/usr/bin/env bash
# Reproduces the paper's section 3 into docs/figures/ (see docs/paper-reproduction.md):
# figure 10 (cube force), figures 11-12 (block), figure 13 (sphere), the three sticks.
# usage: examples/paper/reproduce_all.sh [path/to/tofu-run]     (default build/tools/tofu-run/tofu-run)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
export TOFU_RUN=${1:-${TOFU_RUN:-$root/build/tools/tofu-run/tofu-run}}
# The Debian python3 has python3-h5py/-matplotlib/-numpy (scripts/install-deps.sh);
# another python3 may be used if it has them.
py=python3
for candidate in /usr/bin/python3 python3; do
  if "$candidate" -c "import h5py, matplotlib, numpy" 2>/dev/null; then py=$candidate; break; fi
done
for script in fig10_cube_force.py fig11_12_block.py fig13_sphere.py sticks.py; do
  "$py" "$here/$script"
done
