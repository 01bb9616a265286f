#!/usr/bin/env bash
# Marmot's DFHOCP solver against CasADi + IPOPT on the same instances, in one
# command: builds a Python venv under target/ (casadi from PyPI), runs the
# Marmot bench binary (which records every instance of two receding-horizon
# runs), solves the same instances with IPOPT, and prints the comparison.
#
#   bash bench/nmpc/compare.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
out="$root/target/nmpc-bench"
venv="$out/venv"
mkdir -p "$out"
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import casadi" 2>/dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet casadi numpy
fi
(cd "$root" && cargo bench -p control --bench nmpc -- --out "$out/marmot.json")
"$venv/bin/python" "$root/bench/nmpc/compare.py" "$out/marmot.json"
