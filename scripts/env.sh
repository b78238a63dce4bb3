# Source this (from any shell, without activating the venv) to get the environment that
# `make test` uses:  . scripts/env.sh
_upfc_root="$(cd "$(dirname "${BASH_SOURCE[0]:-$0}")/.." && pwd)"
. "$_upfc_root/.venv/bin/activate"
unset _upfc_root
