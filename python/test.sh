#!/usr/bin/env bash
# Builds the `marmot` Python package in a fresh virtual environment, as a
# user does (`pip install ./python`), and runs its tests (python/tests/)
# against the `marmot` binary of the same checkout. Needs python3 with venv,
# the Rust toolchain, and PyPI (pytest, numpy, matplotlib for examples/python,
# and maturin, which pip fetches into its isolated build environment).
# Usage: [MARMOT_PY_RELEASE=1] python/test.sh [pytest args]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$here")"
# MARMOT_PY_RELEASE=1: install as a user does, `pip install ./python` with
# maturin's own (release) profile, in a venv of its own.
release="${MARMOT_PY_RELEASE:-0}"
if [[ "$release" == 1 ]]; then
    venv="${MARMOT_PY_VENV:-$root/target/python-release-venv}"
else
    venv="${MARMOT_PY_VENV:-$root/target/python-venv}"
fi

rm -rf "$venv"
python3 -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --upgrade pip
"$venv/bin/python" -m pip install --quiet pytest numpy matplotlib

# The binary the tests compare with; the package is built with the same
# dev profile, so that both reuse what `cargo test --workspace` compiled
# (with MARMOT_PY_RELEASE=1, with maturin's release profile instead).
(cd "$root" && cargo build --locked -p marmot --bin marmot)
if [[ "$release" == 1 ]]; then
    "$venv/bin/python" -m pip install --quiet "$here"
else
    MATURIN_PEP517_ARGS="--profile dev --locked" "$venv/bin/python" -m pip install --quiet "$here"
fi

# From the root, so that the installed package, not python/marmot, is imported.
cd "$root"
MARMOT_BIN="$root/target/debug/marmot" "$venv/bin/python" -m pytest -q -p no:cacheprovider python/tests "$@"
