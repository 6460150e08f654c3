#!/usr/bin/env bash
# CI for `quatcopter serve`: the server's tests with real clients (run by
# `cargo test --release` too), then the live page in headless Chromium (which
# also writes target/ci/live.png, the screenshot docs/live.png is taken from).
set -euo pipefail
cd "$(dirname "$0")/../.."
mkdir -p target/ci

cargo build --release -p quatcopter
bash crates/serve/browser-test/run.sh target/release/quatcopter target/ci/live.png
# The replay frames every built-in scene (issue 9): vehicle in view at each
# snapshot, no overlapping labels, no desired position invented.
bash crates/replay/browser-test/framing.sh target/release/quatcopter target/ci/framing
# A build without the front ends (--no-default-features: only the CLI crate
# is compiled again) says how to get them, with exit code 2; then the
# product's binary back.
cargo build --release -q -p quatcopter --no-default-features
status=0
./target/release/quatcopter serve >/dev/null 2>target/ci/serve-without-feature.txt || status=$?
if [ "$status" -ne 2 ] || ! grep -q -- "cargo build --release" target/ci/serve-without-feature.txt; then
  echo "FAIL quatcopter serve without the feature: exit $status" >&2
  exit 1
fi
echo "PASS quatcopter serve without the feature exits 2 and says how to rebuild"
cargo build --release -q -p quatcopter
