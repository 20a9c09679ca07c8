#!/bin/sh
# Runs bench/ompl_compare.py in a throwaway venv (bench/.venv-ompl, git-ignored) with OMPL
# 2.0.1 from PyPI. Arguments pass through, e.g. --seeds 20 --maps asv_rect_50x100.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
venv="$here/.venv-ompl"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet ompl==2.0.1
fi
exec "$venv/bin/python" "$here/ompl_compare.py" "$@"
