#!/usr/bin/env bash
# Installs painterly's Blender add-on and everything it imports into SCRIPTS_DIR:
#   SCRIPTS_DIR/addons/painterly_render   the add-on (this folder's painterly_render)
#   SCRIPTS_DIR/addons/modules/painterly  the painterly Python module, built from python/
# SCRIPTS_DIR defaults to Blender's user scripts folder (asked of `blender`). Blender adds
# both folders to its path; with another SCRIPTS_DIR, run Blender with
# BLENDER_USER_SCRIPTS=SCRIPTS_DIR.
#
# The module is built with maturin, by the Python that PYTHON names (default python3), which
# must have pip and maturin 1.16 (pip install 'maturin==1.16.*'); the wheel is abi3, so it
# loads into Blender's own Python 3.9 or newer. CARGO_TARGET_DIR, if set, is the build's.
set -euo pipefail

usage() {
    sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'
    echo "usage: blender/install.sh [SCRIPTS_DIR]"
}
case "${1:-}" in -h|--help) usage; exit 0 ;; esac
[ $# -le 1 ] || { usage >&2; exit 2; }

here=$(cd "$(dirname "$0")" && pwd)
repo=$(dirname "$here")
python=${PYTHON:-python3}

if [ $# -eq 1 ]; then
    dest=$1
else
    command -v blender >/dev/null || {
        echo "install.sh: no blender on PATH to ask for its scripts folder: give SCRIPTS_DIR" >&2
        exit 1
    }
    dest=$(blender -b --factory-startup --python-expr \
        'import bpy; print("PAINTERLY_SCRIPTS=" + bpy.utils.resource_path("USER") + "/scripts")' \
        2>/dev/null | sed -n 's/^PAINTERLY_SCRIPTS=//p')
    [ -n "$dest" ] || { echo "install.sh: blender did not say where its scripts live: give SCRIPTS_DIR" >&2; exit 1; }
fi

"$python" -c 'import maturin, pip' 2>/dev/null || {
    echo "install.sh: $python cannot import maturin and pip: pip install 'maturin==1.16.*' (or set PYTHON)" >&2
    exit 1
}

mkdir -p "$dest/addons/modules"
echo "install.sh: building the painterly module into $dest/addons/modules"
# maturin runs as a command beside the Python that has it.
PATH="$(dirname "$("$python" -c 'import sys; print(sys.executable)')"):$PATH" \
    "$python" -m pip install -q --no-deps --no-build-isolation --upgrade \
    --target "$dest/addons/modules" "$repo/python"
rm -rf "$dest/addons/painterly_render"
cp -r "$here/painterly_render" "$dest/addons/painterly_render"
find "$dest/addons/painterly_render" -name __pycache__ -prune -exec rm -rf {} +
echo "install.sh: installed painterly_render into $dest/addons"
echo "  render with: BLENDER_USER_SCRIPTS=$dest blender -b --addons painterly_render FILE.blend -E PAINTERLY -f 1"
