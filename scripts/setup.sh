#!/usr/bin/env bash
# Set up the checkout's environment, from nothing or incrementally:
#   1. a virtual environment in .venv (Python 3.11, which the ROS 2 Kilted wheels need)
#   2. pip install -r requirements.txt            (skipped if requirements.txt unchanged)
#   3. build msg_defs/ (upfc_ros_msgs) with CMake and install it into .venv
#                                                 (skipped if msg_defs/ unchanged)
#   4. install upfc_ros itself (editable) and its executables into .venv/lib/upfc_ros/
#                                                 (skipped if setup.py/cfg, package.xml unchanged)
#   5. a small `ros2` launcher in .venv/bin, if no real ros2 is on PATH
#   6. AMENT_PREFIX_PATH & co. in .venv/bin/activate
# Stamps live in .venv/.upfc_stamps/. Environment: PYTHON=/path/to/python3.11 to choose
# the interpreter; UPFC_SETUP_FORCE=1 to redo every step.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
VENV="$ROOT/.venv"
VPY="$VENV/bin/python"
STAMPS="$VENV/.upfc_stamps"
BUILD="$ROOT/build/msg_defs"
T0=$(date +%s)

say() { printf '[setup %3ds] %s\n' "$(( $(date +%s) - T0 ))" "$*"; }
die() { printf 'setup: error: %s\n' "$*" >&2; exit 1; }
hash_files() { sha256sum "$@" | sha256sum | cut -c1-16; }
stamp_ok() { [ -z "${UPFC_SETUP_FORCE:-}" ] && [ -f "$STAMPS/$1" ] && [ "$(cat "$STAMPS/$1")" = "$2" ]; }
stamp_set() { mkdir -p "$STAMPS"; printf '%s\n' "$2" > "$STAMPS/$1"; }
pip_quiet() {  # pip without its harmless "Location ... is ignored" noise; pip's status
    "$VPY" -m pip "$@" 2>&1 | { grep -v -E 'Location .* is ignored|^\s*$' || true; }
}
# Build tools for installing upfc_ros itself (--no-build-isolation): a fresh venv of
# Python 3.11 has an old setuptools and no wheel. Part of the requirements stamp.
BOOTSTRAP_PKGS="pip==26.3 setuptools==79.0.1 wheel==0.48.0"

# --- 1. virtual environment -------------------------------------------------------
find_python() {
    local c
    for c in "${PYTHON:-}" python3.11 python3 python; do
        [ -n "$c" ] || continue
        command -v "$c" >/dev/null 2>&1 || continue
        if "$c" -c 'import sys; sys.exit(sys.version_info[:2] != (3, 11))' 2>/dev/null; then
            command -v "$c"; return 0
        fi
    done
    return 1
}
if [ ! -x "$VPY" ] || ! "$VPY" -c 'import sys' >/dev/null 2>&1; then
    PY="$(find_python)" || die "Python 3.11 not found (the ROS 2 Kilted wheels are cp311). Install it, or set PYTHON=/path/to/python3.11."
    say "creating virtual environment .venv with $PY"
    rm -rf "$VENV"
    "$PY" -m venv "$VENV"
fi

# Serialize concurrent set-ups (several `make test` in one checkout).
exec 9> "$VENV/.setup.lock"
flock 9

# --- 2. requirements --------------------------------------------------------------
REQ_HASH="$( (sha256sum requirements.txt; echo "$BOOTSTRAP_PKGS") | sha256sum | cut -c1-16)"
if stamp_ok requirements "$REQ_HASH"; then
    say "requirements.txt unchanged, packages up to date"
else
    say "installing requirements.txt into .venv (ROS 2 wheels, numpy, scipy, ...; first time: a few minutes)"
    # shellcheck disable=SC2086
    pip_quiet install --quiet $BOOTSTRAP_PKGS || die "could not install $BOOTSTRAP_PKGS into .venv"
    pip_quiet install --progress-bar off -r requirements.txt \
        | { grep -E '^(Collecting|Successfully|ERROR|error)' \
            | sed -E -e 's/^Collecting ([^ ]+).*/  fetching \1/' -e 's/^(Successfully installed).*/  \1/' || true; } \
        || die "pip install -r requirements.txt failed (see above)"
    "$VPY" -c 'import rclpy, numpy, scipy, yaml, rosbags, mcap' \
        || die "the packages of requirements.txt do not import; see the pip output above"
    stamp_set requirements "$REQ_HASH"
fi

# --- 3. interfaces: msg_defs/ -> upfc_ros_msgs in .venv ----------------------------
command -v cmake >/dev/null || die "cmake not found: install CMake >= 3.16 (apt-get install cmake)"
command -v cc >/dev/null || command -v gcc >/dev/null \
    || die "no C compiler found: install gcc and g++ (apt-get install build-essential)"
MSG_HASH="$( (cd msg_defs && find . -type f ! -name '*~' | LC_ALL=C sort | xargs sha256sum; echo "$REQ_HASH $VPY") | sha256sum | cut -c1-16)"
if stamp_ok msgs "$MSG_HASH" && "$VPY" -c 'import upfc_ros_msgs.msg' >/dev/null 2>&1; then
    say "msg_defs/ unchanged, upfc_ros_msgs up to date"
else
    say "building msg_defs/ (upfc_ros_msgs) with CMake into .venv"
    export AMENT_PREFIX_PATH="$VENV" CMAKE_PREFIX_PATH="$VENV"
    export PATH="$VENV/bin:$PATH"
    LOG="$ROOT/build/msg_defs.log"
    mkdir -p "$BUILD"
    OLD_MANIFEST="$ROOT/build/msg_defs.manifest.previous"
    if [ -f "$BUILD/install_manifest.txt" ]; then cp "$BUILD/install_manifest.txt" "$OLD_MANIFEST"; fi
    # A .msg/.srv added or removed: start the build afresh (no stale generated code).
    MSG_NAMES="$(cd msg_defs && find . -type f | LC_ALL=C sort | sha256sum | cut -c1-16)"
    if ! stamp_ok msg_names "$MSG_NAMES"; then rm -rf "$BUILD"; mkdir -p "$BUILD"; fi
    if ! { cmake -S msg_defs -B "$BUILD" -DCMAKE_INSTALL_PREFIX="$VENV" \
              -DPython3_EXECUTABLE="$VPY" -DBUILD_TESTING=OFF \
           && cmake --build "$BUILD" -j "$(nproc)" \
           && cmake --install "$BUILD"; } > "$LOG" 2>&1; then
        tail -n 40 "$LOG" >&2
        die "building msg_defs/ failed; full log: $LOG"
    fi
    # Uninstall what the previous build installed and this one did not (a removed .msg).
    if [ -f "$OLD_MANIFEST" ]; then
        LC_ALL=C comm -23 <(LC_ALL=C sort -u "$OLD_MANIFEST") \
                          <(LC_ALL=C sort -u "$BUILD/install_manifest.txt") \
            | xargs -r -d '\n' rm -f
        rm -f "$OLD_MANIFEST"
    fi
    env -u AMENT_PREFIX_PATH "$VPY" -c 'import upfc_ros_msgs.msg, upfc_ros_msgs.srv' \
        || die "upfc_ros_msgs was built but does not import; see $LOG"
    stamp_set msgs "$MSG_HASH"
    stamp_set msg_names "$MSG_NAMES"
fi

# --- 4. upfc_ros itself -----------------------------------------------------------
PKG_HASH="$(hash_files setup.py setup.cfg package.xml resource/upfc_ros)"
if stamp_ok package "$PKG_HASH" && [ -x "$VENV/lib/upfc_ros/plant" ]; then
    say "upfc_ros installed (editable), executables up to date"
else
    say "installing upfc_ros (editable) into .venv"
    PYTHONWARNINGS=ignore pip_quiet install --quiet --no-deps --no-build-isolation -e . \
        || die "pip install -e . failed"
    # ros2 run looks for lib/<pkg>/<exe>; pip puts console scripts in bin/, so link them.
    "$VPY" - "$VENV" <<'PY'
import os, sys
from importlib.metadata import distribution
venv = sys.argv[1]
libdir = os.path.join(venv, 'lib', 'upfc_ros')
os.makedirs(libdir, exist_ok=True)
names = {ep.name for ep in distribution('upfc_ros').entry_points if ep.group == 'console_scripts'}
for f in os.listdir(libdir):
    if f not in names:
        os.remove(os.path.join(libdir, f))
for n in sorted(names):
    link = os.path.join(libdir, n)
    if os.path.lexists(link):
        os.remove(link)
    os.symlink(os.path.join('..', '..', 'bin', n), link)
# An editable install skips setup.py's data_files: put them where colcon would.
import shutil
share = os.path.join(venv, 'share')
marker = os.path.join(share, 'ament_index', 'resource_index', 'packages', 'upfc_ros')
os.makedirs(os.path.dirname(marker), exist_ok=True)
shutil.copyfile('resource/upfc_ros', marker)
os.makedirs(os.path.join(share, 'upfc_ros'), exist_ok=True)
shutil.copyfile('package.xml', os.path.join(share, 'upfc_ros', 'package.xml'))
config = os.path.join(share, 'upfc_ros', 'config')   # live view of the checkout's config/
if os.path.lexists(config):
    os.remove(config) if os.path.islink(config) else shutil.rmtree(config)
os.symlink(os.path.abspath('config'), config)
PY
    stamp_set package "$PKG_HASH"
fi

# --- 5. ros2 launcher ---------------------------------------------------------------
REAL_ROS2="$(PATH="$(printf '%s' "$PATH" | tr ':' '\n' | grep -v -x -F "$VENV/bin" | paste -sd:)" command -v ros2 || true)"
if [ -n "$REAL_ROS2" ]; then
    say "using the installed ROS 2 command $REAL_ROS2 (no launcher installed)"
    rm -f "$VENV/bin/ros2"
else
    { printf '#!%s\n' "$VPY"; tail -n +2 scripts/ros2_launcher.py; } > "$VENV/bin/ros2.tmp"
    chmod +x "$VENV/bin/ros2.tmp"
    mv -f "$VENV/bin/ros2.tmp" "$VENV/bin/ros2"
fi

# --- 6. activate sets the ROS environment --------------------------------------------
if ! grep -q '>>> upfc_ros >>>' "$VENV/bin/activate"; then
    cat >> "$VENV/bin/activate" <<'SH'
# >>> upfc_ros >>> (added by scripts/setup.sh)
case ":${AMENT_PREFIX_PATH:-}:" in *":$VIRTUAL_ENV:"*) ;; *)
    export AMENT_PREFIX_PATH="$VIRTUAL_ENV${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}" ;; esac
case ":${CMAKE_PREFIX_PATH:-}:" in *":$VIRTUAL_ENV:"*) ;; *)
    export CMAKE_PREFIX_PATH="$VIRTUAL_ENV${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}" ;; esac
# <<< upfc_ros <<<
SH
fi

# --- 7. compile the Numba kernel once (cached in upfc_ros/grid/__pycache__) -----------
# Every node process would otherwise compile it on its first step (10-20 s on 2 cores).
KERNEL_HASH="$(hash_files upfc_ros/grid/kernel.py)"
if stamp_ok kernel "$KERNEL_HASH" && ls upfc_ros/grid/__pycache__/kernel.*.nbi >/dev/null 2>&1; then
    say "numba kernel cache up to date"
else
    say "compiling the numba kernel (once)"
    "$VPY" -c 'from upfc_ros.grid import Simulator; s = Simulator("two_machine"); s.step(1); s.advance_frozen(2); s.snapshot(); s.f(s.x, s.cmd)' \
        || die "the grid kernel does not compile; see above"
    stamp_set kernel "$KERNEL_HASH"
fi

say "done: . .venv/bin/activate && ros2 run upfc_ros plant --help"
