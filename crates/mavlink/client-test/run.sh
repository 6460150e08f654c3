#!/usr/bin/env bash
# The MAVLink vehicle against real clients: pymavlink and MAVSDK-Python
# (4.x: the native binding, libcmavsdk.so in the wheel) in a venv under
# target/ (the crate's own tests run in `cargo test --release`). Runs on a
# clean clone: Rust, CPython 3.11 + pip.
set -euo pipefail
cd "$(dirname "$0")/../../.."

cargo build --release -q -p quatcopter

venv=target/mavlink-venv
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
"$venv/bin/pip" install -q --disable-pip-version-check pymavlink==2.4.50 mavsdk==4.1.0

here=crates/mavlink/client-test
"$venv/bin/python" "$here/test_pymavlink.py" target/release/quatcopter
"$venv/bin/python" "$here/test_mavsdk.py" target/release/quatcopter 2> target/mavlink-mavsdk.log \
  || { cat target/mavlink-mavsdk.log; exit 1; }
# Issue 20, point 6: the same drone-app flight at --speed 1, 4 and 10 (about
# 70 s of wall time; fails until the autopilot flies like PX4's position
# controller).
"$venv/bin/python" "$here/test_mavsdk_speeds.py" target/release/quatcopter
