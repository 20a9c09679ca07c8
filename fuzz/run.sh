#!/bin/sh
# Builds the libFuzzer targets on the stable toolchain and runs one.
#   fuzz/run.sh build                 build every target (release, coverage-instrumented)
# FUZZ_PROFILE=smoke builds with the quicker-to-compile smoke profile (CI's smoke run).
#   fuzz/run.sh TARGET [SECONDS] [ARGS] run TARGET for SECONDS (default 60) under a 2 GiB
#                                      memory cap and a 1 s timeout an input
# New inputs go to fuzz/work/TARGET (ignored by git); the committed corpus fuzz/corpus/TARGET
# is read as seeds. Crashes are written to fuzz/artifacts/TARGET/.
set -eu
cd "$(dirname "$0")"
TRIPLE=$(rustc -vV | sed -n 's/^host: //p')
export RUSTFLAGS="-Cpasses=sancov-module -Cllvm-args=-sanitizer-coverage-level=4 \
-Cllvm-args=-sanitizer-coverage-inline-8bit-counters -Cllvm-args=-sanitizer-coverage-pc-table \
-Cllvm-args=-sanitizer-coverage-trace-compares --cfg fuzzing"
PROFILE=${FUZZ_PROFILE:-release}
if [ "${1:-}" = build ]; then
    exec cargo build --profile "$PROFILE" --target "$TRIPLE" --bins
fi
TARGET=$1
SECONDS_=${2:-60}
shift; [ $# -gt 0 ] && shift
cargo build --profile "$PROFILE" --target "$TRIPLE" --bin "$TARGET"
mkdir -p "work/$TARGET" "artifacts/$TARGET"
exec "target/$TRIPLE/$PROFILE/$TARGET" "work/$TARGET" "corpus/$TARGET" \
    -max_total_time="$SECONDS_" -rss_limit_mb=2048 -malloc_limit_mb=2048 -timeout=1 \
    -max_len=65536 -artifact_prefix="artifacts/$TARGET/" -print_final_stats=1 "$@"
