#!/usr/bin/env bash
# Opens a run's report.html (`perform-cli run --html`) in a real headless browser and checks
# that it renders: Debian's chromium (installed here when absent; CI runs as root) loads the
# file offline, its DOM is dumped and the tables and inline SVG figures counted against the
# file's own, and a screenshot is saved beside the report. Exit 0 when all is well.
#
# Usage: scripts/html-check.sh [OUT_DIR]   (default: target/html-check)
# PERFORM_CLI=path/to/perform-cli uses that binary instead of building one.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-target/html-check}"
fixture="fixtures/case-study-1.toml"
fail() { echo "html-check: $*" >&2; exit 1; }

if ! command -v chromium >/dev/null 2>&1; then
    echo "html-check: installing Debian's chromium"
    sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq chromium >/dev/null
fi

cli="${PERFORM_CLI:-}"
if [ -z "$cli" ]; then
    cargo build -q -p perform-cli --locked
    cli=./target/debug/perform-cli
fi
rm -rf "$out"
"$cli" run "$fixture" --fast --html --out "$out" >/dev/null
report="$(cd "$out" && pwd)/report.html"
[ -s "$report" ] || fail "$report was not written"

# Nothing may be loaded from elsewhere: no src or href to a URL.
if grep -Eiq '(src|href)="(https?:)?//' "$report"; then
    fail "$report refers to an external URL"
fi

profile="$(mktemp -d)"
trap 'rm -rf "$profile"' EXIT
browse() {
    timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
        --disable-background-networking --disable-component-update --disable-sync \
        --user-data-dir="$profile" "$@" 2>/dev/null
}

dom="$out/report.dom.html"
browse --dump-dom "file://$report" >"$dom" || fail "chromium could not open $report"
count() { grep -o "$1" "$2" | wc -l | tr -d ' '; }
want_tables=$(count '<table' "$report")
want_svgs=$(count '<svg' "$report")
got_tables=$(count '<table' "$dom")
got_svgs=$(count '<svg' "$dom")
got_text=$(count '<text' "$dom")
[ "$want_tables" -ge 4 ] || fail "report.html has $want_tables tables, expected at least 4"
[ "$want_svgs" -ge 1 ] || fail "report.html has no figure"
[ "$got_tables" -eq "$want_tables" ] || fail "browser DOM has $got_tables tables, file $want_tables"
[ "$got_svgs" -eq "$want_svgs" ] || fail "browser DOM has $got_svgs svg figures, file $want_svgs"
[ "$got_text" -gt 0 ] || fail "browser DOM has no SVG text (axes, legends)"
grep -q "case-study-1" "$dom" || fail "browser DOM lacks the scenario name"

shot="$out/report.png"
browse --screenshot="$shot" --window-size=1280,2400 --hide-scrollbars "file://$report" >/dev/null \
    || fail "chromium could not take a screenshot"
# A blank page compresses to a few kilobytes; the tables and figures do not.
size=$(wc -c <"$shot" | tr -d ' ')
[ "$size" -gt 50000 ] || fail "screenshot $shot is $size bytes: blank?"
echo "html-check: $report renders ($got_tables tables, $got_svgs figures); screenshot $shot"
