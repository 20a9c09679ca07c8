#!/usr/bin/env bash
# it2fuzzy vs ferrifuzz 0.2.1, same system and inputs, one run. Makes a throwaway venv under
# bench/.venv-fuzzy (git-ignored), builds the it2fuzzy throughput example, runs the driver.
set -euo pipefail
cd "$(dirname "$0")/.."
VENV=bench/.venv-fuzzy
if [ ! -x "$VENV/bin/python" ]; then
    python3 -m venv "$VENV"
fi
"$VENV/bin/pip" install -q ferrifuzz==0.2.1
cargo build -q --release -p it2fuzzy --example throughput
# One core for both: ferrifuzz's batch API uses rayon.
export RAYON_NUM_THREADS=1
exec taskset -c 0 "$VENV/bin/python" bench/fuzzy_compare.py "$@"
