#!/usr/bin/env bash
# Runs every built-in scenario (as `quatcopter scenarios` lists the built-in
# table) and checks in headless Chromium that each replay frames its scene
# (framing.mjs). Installs Chromium and playwright-core as run.sh does.
#
# usage: framing.sh QUATCOPTER_BINARY OUT_DIR
set -euo pipefail
if [ "$#" -ne 2 ]; then
  echo "usage: $0 QUATCOPTER_BINARY OUT_DIR" >&2
  exit 2
fi
bin="$(realpath "$1")"
out="$(realpath -m "$2")"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
if [ ! -x /usr/bin/chromium ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update
  apt-get install -y chromium
fi
cd "$here"
if [ ! -d node_modules ]; then
  PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund
fi
mapfile -t names < <("$bin" scenarios | awk '/^  [a-z]/ {print $1}')
if [ "${#names[@]}" -lt 1 ]; then
  echo "error: no built-in scenarios listed" >&2
  exit 1
fi
# The folder is this test's own: emptied, so a second run finds no
# screenshot of the first where a run folder goes.
rm -rf "$out"
mkdir -p "$out"
for name in "${names[@]}"; do
  # A run that diverges or crashes still writes its replay (exit 3 or 4).
  "$bin" run "$name" --out "$out/$name" --quiet || { s=$?; [ "$s" -eq 3 ] || [ "$s" -eq 4 ] || exit "$s"; }
done
exec node framing.mjs "$out" "${names[@]}"
