#!/usr/bin/env bash
# Runs the headless-Chromium test of a replay.html, installing what is missing:
# Debian's Chromium (as root, only if /usr/bin/chromium is absent) and the
# pinned playwright-core (npm ci, only if node_modules is absent). Never
# downloads a browser build of its own.
#
# usage: run.sh REPLAY_HTML LOG_CSV SCREENSHOT_PNG [--max-mb=5] [--max-ready-ms=2000]
set -euo pipefail

if [ "$#" -lt 3 ]; then
  echo "usage: $0 REPLAY_HTML LOG_CSV SCREENSHOT_PNG [--max-mb=5] [--max-ready-ms=2000]" >&2
  exit 2
fi

# Resolve the paths before changing directory.
html="$(realpath "$1")"
csv="$(realpath "$2")"
png="$(realpath -m "$3")"
shift 3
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
  # The lock file pins playwright-core; it ships no browser and fetches none.
  PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund
fi

exec node test.mjs "$html" "$csv" "$png" "$@"
