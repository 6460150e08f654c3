#!/usr/bin/env bash
# Headless-Chromium test of the live page of `quatcopter serve`: starts the
# server on a free loopback port, runs test.mjs against it, stops it.
# Installs what is missing as the replay's test does: Debian's Chromium (as
# root, only if /usr/bin/chromium is absent) and the pinned playwright-core
# (npm ci, only if node_modules is absent); never downloads a browser.
#
# usage: run.sh QUATCOPTER_BINARY SCREENSHOT_PNG [--pacing-seconds=N]
#   (the binary built with --features serve)
set -euo pipefail

if [ "$#" -lt 2 ]; then
  echo "usage: $0 QUATCOPTER_BINARY SCREENSHOT_PNG [--pacing-seconds=N]" >&2
  exit 2
fi
bin="$(realpath "$1")"
png="$(realpath -m "$2")"
shift 2
mkdir -p "$(dirname "$png")"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$here"

if [ ! -x /usr/bin/chromium ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "error: /usr/bin/chromium is missing; install it (apt-get install -y chromium) or run as root" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update
  apt-get install -y chromium
fi
if ! command -v node >/dev/null 2>&1; then
  echo "error: node (>= 20) is required" >&2
  exit 1
fi
if [ ! -d node_modules ]; then
  PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund
fi

work="$(mktemp -d)"
server_pid=""
cleanup() {
  if [ -n "$server_pid" ]; then kill "$server_pid" 2>/dev/null || true; wait "$server_pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT

# The columns `quatcopter run` writes, to compare the download with.
"$bin" run paper-loop --out "$work/run" --quiet

"$bin" serve hover --port 0 >"$work/serve.out" 2>&1 &
server_pid=$!
url=""
for _ in $(seq 1 100); do
  url="$(grep -o 'http://127\.0\.0\.1:[0-9]*/' "$work/serve.out" | head -n 1 || true)"
  [ -n "$url" ] && break
  if ! kill -0 "$server_pid" 2>/dev/null; then cat "$work/serve.out" >&2; exit 1; fi
  sleep 0.1
done
if [ -z "$url" ]; then echo "error: the server printed no URL" >&2; cat "$work/serve.out" >&2; exit 1; fi
grep -q "this machine only" "$work/serve.out" || { echo "error: the server did not say it binds to loopback" >&2; exit 1; }

node test.mjs "$url" "$work/run/log.csv" "$png" "$@"
