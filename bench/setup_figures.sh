#!/usr/bin/env bash
# Print the set-up figures: time from nothing, re-run time, environment size.
# Copies the working tree with .git (without .venv and build outputs) to a temporary directory,
# runs `make setup` there twice, then `make test` and `make demo`.
#   bench/setup_figures.sh            # pip's download cache as it is
#   PIP_NO_CACHE_DIR=1 bench/setup_figures.sh   # download everything again
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
d="$(mktemp -d)"
trap 'rm -rf "$d"' EXIT
mkdir -p "$d/p"
tar -C "$ROOT" --exclude ./.venv --exclude ./build --exclude ./install --exclude ./log \
    --exclude ./.pytest_cache --exclude '__pycache__' --exclude '*.egg-info' -cf - . \
    | tar -C "$d/p" -xf -
cd "$d/p"
t() { local s=$(date +%s.%N); "$@" > "$d/out.log" 2>&1 || { tail -50 "$d/out.log" >&2; exit 1; }
      python3 -c "print(f'{$(date +%s.%N) - $s:.1f}')"; }
echo "setup from nothing:   $(t make setup) s"
echo "setup re-run:         $(t make setup) s"
echo "environment (.venv):  $(du -sh .venv | cut -f1)"
echo "build/ (msg_defs):    $(du -sh build | cut -f1)"
echo "make test:            $(t make test) s ($(grep -Eo '[0-9]+ passed' "$d/out.log" | tail -1))"
echo "make demo:            $(t make demo) s"
