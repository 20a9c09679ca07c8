#!/usr/bin/env bash
# Our graph planners (planners::graph A*, JPS, Theta*, Lazy Theta*) against the closest Rust
# peer, crates.io `rust_robotics_planning` 0.1.0 (rsasaki0109/rust_robotics), on the Moving
# AI queries of crates/planners/benches/grid_search.rs: median time per query, speed ratio,
# mean path length, exactness against the benchmark optimum, validity of every path under
# our exact line of sight, and what each library does with bad queries (blocked start, goal
# outside, unreachable goal, 0x0 and 1x1 maps). Prints a markdown table at the end.
#
# How: copies the small crate in bench/rust_robotics_compare/ to a throwaway directory under
# ${TMPDIR:-/tmp} (outside this checkout, where cargo would take it for an unlisted
# workspace member), points its path dependencies at this checkout's crates/grid and
# crates/planners, builds it with --release against its own Cargo.lock (seeded from the
# workspace's, so our crates build with the same dependency versions) and runs it on this
# checkout's fixtures/data. Installs nothing into the workspace; the build cache in the
# throwaway directory is reused between runs.
#
# Usage: bench/rust_robotics_compare.sh [--maps arena2,maze512-1-0] [--repeats N] [--queries N]
# (defaults: all six maps, 5 runs per query, 50 queries per map). Timings are per query on
# one thread; on a shared machine they are indicative only.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
src="$root/bench/rust_robotics_compare"
work="${TMPDIR:-/tmp}/perform-rust-robotics-compare"
mkdir -p "$work"
rm -rf "$work/src"
cp -R "$src/src" "$work/src"
sed -e "s#@GRID@#$root/crates/grid#" -e "s#@PLANNERS@#$root/crates/planners#" \
    "$src/Cargo.toml.in" > "$work/Cargo.toml"
# Seed the lock from the workspace; cargo adds the peer's dependencies and drops the rest.
cp "$root/Cargo.lock" "$work/Cargo.lock"
cargo build -q --release --manifest-path "$work/Cargo.toml"
echo "# built in $work; rustc $(rustc --version | cut -d' ' -f2); lock has:" \
    $(grep -A1 -E '^name = "(rust_robotics_planning|rust_robotics_core|parry2d-f64)"' \
        "$work/Cargo.lock" | grep -v -- -- | paste -sd' ' | sed 's/name = //g; s/version = //g; s/"//g')
exec "$work/target/release/rust-robotics-compare" --data "$root/fixtures/data" "$@"
