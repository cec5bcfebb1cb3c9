#!/usr/bin/env bash
# The Python package's CI step (run by .ci/run after the Rust tests): rustfmt of the bindings
# (their own cargo workspace), `pip install ./python` in a fresh virtual environment (maturin from PyPI
# builds the abi3 wheel in release mode), then pytest against the da-tpp binary the Rust tests built.
# The venv lives in $DA_TPP_VENV (default target/python-venv); the cargo build shares ../target.
set -euo pipefail
cd "$(dirname "$0")"
repo="$(cd .. && pwd)"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$repo/target}"
venv="${DA_TPP_VENV:-$repo/target/python-venv}"

echo "-- rustfmt (python/)"
cargo fmt -- --check
# Clippy of the bindings is left to developers (`cargo clippy --features extension-module --all-targets` in
# python/): it compiles the whole supervisor once more, about 15 minutes of CI on 2 cores.

echo "-- pip install ./python (maturin, release, abi3)"
started=$(date +%s)
python3 -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check --upgrade pip
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check "$repo/python" pytest
echo "   built and installed in $(( $(date +%s) - started )) s"

echo "-- pytest (python/tests)"
export DA_TPP_BIN="${DA_TPP_BIN:-$repo/target/debug/da-tpp}"
set +e
(cd "$repo" && "$venv/bin/python" -m pytest -q python/tests)
rc=$?
set -e
case $rc in
  0) ;;
  5) echo "python/ci.sh: pytest collected no tests" >&2; exit 1 ;;
  *) echo "python/ci.sh: pytest failed (exit $rc)" >&2; exit "$rc" ;;
esac
