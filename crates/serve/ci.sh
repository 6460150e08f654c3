#!/usr/bin/env bash
# CI for `quatcopter serve` (the optional `serve` feature): the server's tests
# with real clients, then the live page in headless Chromium (which also
# writes target/ci/live.png, the screenshot docs/live.png is taken from).
set -euo pipefail
cd "$(dirname "$0")/../.."
mkdir -p target/ci

# With the CLI in the selection, so the shared crates resolve the features
# `cargo test --release` built them with and are not compiled again.
cargo test --release -p quatcopter -p quatcopter-world -p quatcopter-serve
cargo build --release -p quatcopter --features serve
bash crates/serve/browser-test/run.sh target/release/quatcopter target/ci/live.png
# A build without the feature says how to get it, with exit code 2.
cargo build --release -p quatcopter
status=0
./target/release/quatcopter serve >/dev/null 2>target/ci/serve-without-feature.txt || status=$?
if [ "$status" -ne 2 ] || ! grep -q -- "--features serve" target/ci/serve-without-feature.txt; then
  echo "FAIL quatcopter serve without the feature: exit $status" >&2
  exit 1
fi
echo "PASS quatcopter serve without the feature exits 2 and says how to rebuild"
# The replay frames every built-in scene (issue 9): vehicle in view at each
# snapshot, no overlapping labels, no desired position invented.
bash crates/replay/browser-test/framing.sh target/release/quatcopter target/ci/framing
