#!/usr/bin/env bash
# The README's set-up figures, measured: a fresh clone of this checkout's
# commit in a scratch folder, the crates downloaded first (not timed), then
# the README's first command (builds and flies) and its second (the tests,
# reusing that build), each timed, with no compiler cache and nothing else
# shared with this checkout's target/. The commands are read from the
# README's first code block, so the figures are always of what it says.
#
#   bash scripts/setup-time.sh            # prints both figures and the test count
#
# Run it on a quiet machine: the figures are wall time. The scratch folder
# is removed at the end, also on failure or Ctrl-C.
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
commit="$(git -C "$repo" rev-parse HEAD)"

# The README's first ```sh block, comments dropped: exactly two commands.
mapfile -t commands < <(awk '/^```sh$/ {on=1; next} on && /^```$/ {exit} on' "$repo/README.md" \
  | sed -e 's/[[:space:]]*#.*$//' -e '/^[[:space:]]*$/d')
if [ "${#commands[@]}" -ne 2 ]; then
  echo "error: the README's first code block has ${#commands[@]} commands, not 2: ${commands[*]}" >&2
  exit 1
fi

scratch="$(mktemp -d "${TMPDIR:-/tmp}/quatcopter-setup.XXXXXX")"
trap 'rm -rf "$scratch"' EXIT
git clone -q --no-local "$repo" "$scratch/quatcopter"
cd "$scratch/quatcopter"
git checkout -q "$commit"
unset RUSTC_WRAPPER CARGO_TARGET_DIR CARGO_BUILD_RUSTC_WRAPPER
cargo fetch -q

machine="$(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')"
echo "commit $commit on $machine, $(rustc --version)"

# Wall time of one command, as "M min S s"; its output kept in the scratch folder.
timed() {
  local log="$1"
  shift
  local start end
  start=$(date +%s.%N)
  if ! bash -c "$*" >"$log" 2>&1; then
    tail -n 30 "$log" >&2
    echo "error: \`$*\` failed (its output above)" >&2
    exit 1
  fi
  end=$(date +%s.%N)
  awk -v s="$start" -v e="$end" 'BEGIN { t = e - s; printf "%d min %d s", int(t / 60), int(t % 60 + 0.5) }'
}

first=$(timed "$scratch/first.log" "${commands[0]}")
echo "first command  (${commands[0]}): $first"
second=$(timed "$scratch/second.log" "${commands[1]}")
tests=$(awk '/^test result:/ { n += $4 } END { print n + 0 }' "$scratch/second.log")
echo "second command (${commands[1]}): $second, $tests tests passed"
