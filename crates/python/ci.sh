#!/usr/bin/env bash
# CI for the Python package: a fresh venv under target/, the package
# installed by the README's one command (maturin from the package index
# builds the abi3 wheel into the workspace's target/), its optional extras,
# pytest, and RotorPy (the independent model test_rotorpy.py compares the
# Crazyflie preset with); then the one-line smoke test of a fresh install.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD

python=${PYTHON:-python3}
venv=target/python-ci/venv
rm -rf "$venv"
"$python" -m venv "$venv"
"$venv/bin/python" -m pip install --quiet './crates/python[gym,pandas,ray]' pytest mypy \
  pyulog mcap jsonschema foxglove-schemas-protobuf \
  'rotorpy==3.0.0'  # the readers the log.ulg / log.mcap tests use; the independent model the crazyflie-2.1 preset is checked against

# The CLI the tests compare with (already built by `cargo test --release`).
cargo build --release --quiet -p quatcopter
export QUATCOPTER_BIN="$root/target/release/quatcopter"
# The Betaflight firmware, when installed (.ci/run's firmware stage installs
# it first): test_betaflight.py flies it, and skips without it.
if [ -x "$root/target/betaflight-venv/bin/python" ] && exe="$(BETAFLIGHT_VENV="$root/target/betaflight-venv" bash "$root/crates/betaflight/firmware.sh" 2>/dev/null)"; then
  export BETAFLIGHT_SITL="$exe"
fi

# Run from outside the source tree so the installed package is the one tested.
cd target/python-ci
"$root/$venv/bin/python" -c \
  "import quatcopter; print(quatcopter.run(quatcopter.load('paper-circle')).summary)"
# The typed stubs say what the native module has, and no more.
"$root/$venv/bin/python" -m mypy.stubtest quatcopter._native
"$root/$venv/bin/python" -m pytest -q -p no:cacheprovider "$root/crates/python/tests"
