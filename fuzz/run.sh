#!/usr/bin/env bash
# Runs the fuzz targets (libFuzzer through libfuzzer-sys, cargo-fuzz's layout)
# on the stable toolchain: each TARGET for SECONDS (default 10), seeded from the
# shipped scenarios, with the working corpus in fuzz/corpus/TARGET and any
# crash in fuzz/artifacts/TARGET. Exits non-zero on a crash.
#
#   bash fuzz/run.sh                 # the CI smoke run: 10 s each
#   bash fuzz/run.sh 600             # the long run: 10 min each
#   bash fuzz/run.sh 600 scheme      # one target
#
# It builds with the flags `cargo fuzz build --sanitizer none` passes
# (SanitizerCoverage through -Cpasses/-Cllvm-args, all stable), so cargo-fuzz
# need not be installed; with it, `cargo fuzz run TARGET --sanitizer none`
# (from fuzz/) does the same. AddressSanitizer needs nightly's -Zsanitizer and
# is not used: the targets are safe Rust, where a panic (with debug
# assertions and overflow checks on) is the finding.
set -euo pipefail
cd "$(dirname "$0")"
seconds=${1:-10}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scenario scheme log)

triple=$(rustc -vV | sed -n 's/^host: //p')
export RUSTFLAGS="-Cpasses=sancov-module -Cllvm-args=-sanitizer-coverage-level=4 \
-Cllvm-args=-sanitizer-coverage-inline-8bit-counters -Cllvm-args=-sanitizer-coverage-pc-table \
-Cllvm-args=-sanitizer-coverage-trace-compares --cfg fuzzing \
-Cllvm-args=-simplifycfg-branch-fold-threshold=0 -Cllvm-args=-sanitizer-coverage-stack-depth \
-Cdebug-assertions -Coverflow-checks"
cargo build --release --target "$triple" --bins
bin="target/$triple/release"

# Seeds: the shipped scenarios; their scheme sections; logs written from
# them by hand-sized examples (a header, rows, empty fields, NaN, inf).
seed() {
  local t=$1 dir=corpus/$1
  mkdir -p "$dir" "artifacts/$t"
  case $t in
    scenario) cp ../scenarios/*.toml "$dir/" ;;
    scheme)
      for f in ../scenarios/*scheme*.toml; do
        sed -n '/^\[controller.scheme\]/,/^\[trajectory\]/p' "$f" | sed '$d' \
          > "$dir/$(basename "$f" .toml).section"
      done ;;
    log)
      printf 't,x,y,z,qw,qx,qy,qz\n0,0,0,1,1,0,0,0\n0.01,0.1,0,1,1,0,0,0\n' > "$dir/minimal.csv"
      printf 't,x,y,z,qw,qx,qy,qz,x_d,y_d,z_d,wx,wy,wz,saturated\n0,0,0,1,1,0,0,0,,,,0,0,0,0\n0.5,1e308,-1e308,NaN,1,0,0,0,1,2,3,inf,-inf,0,1\n1,2,3,4,0.7,0.7,0,0,1,2,3,0.1,0.2,0.3,0\n' > "$dir/gaps.csv" ;;
  esac
}

status=0
for t in "${targets[@]}"; do
  seed "$t"
  echo "fuzz: $t for ${seconds} s"
  # -max_len: scenarios are text files of a few kB; 64 kB leaves room.
  if ! "$bin/$t" -max_total_time="$seconds" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
      -artifact_prefix="artifacts/$t/" -print_final_stats=1 "corpus/$t" 2>"artifacts/$t.log"; then
    status=1
    echo "fuzz: $t FOUND A CRASH (fuzz/artifacts/$t/):"
    tail -40 "artifacts/$t.log"
  fi
  grep -E "^stat::(number_of_executed_units|peak_rss_mb)|^Done" "artifacts/$t.log" || tail -3 "artifacts/$t.log"
done
exit $status
