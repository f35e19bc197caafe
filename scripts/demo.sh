#!/usr/bin/env bash
# The README's first command (`make demo`): builds the library, installs it into build/prefix,
# builds the C/C++ examples against the installed package, and runs the demo, the
# FreeCAD-style snapping demo freecad_snap on its built-in model:
#   - with a display ($DISPLAY set): the interactive window;
#   - without one: one scripted run under xvfb-run (tests/examples/snap/demo.script: a wire
#     drawn through endpoint, midpoint, centre and intersection snaps, then an extension
#     guide) that prints one line per snap and writes the last frame to build/demo.png.
#
# Usage: scripts/demo.sh [--screenshots] [--viewer] [-- DEMO ARGS...]
#   --screenshots  regenerate the documentation images in docs/images/ (needs xvfb-run):
#                  snap_endpoint, snap_midpoint, snap_center, snap_intersection,
#                  snap_extension, snap_model (the demo run) and viewer_* (glfw_viewer)
#   --viewer       run glfw_viewer (the picking viewer) instead of the snap demo
#   --snap         the snap demo (the default; kept for older instructions)
#   DEMO ARGS      passed to the demo, e.g. `-- my_part.stl` (a mesh file instead of the
#                  built-in model)
set -euo pipefail

ROOT=$(cd "$(dirname "$0")/.." && pwd)
PREFIX=$ROOT/build/prefix
EXAMPLES=$ROOT/build/examples
SCREENSHOTS=0
DEMO=freecad_snap
while [ $# -gt 0 ]; do
    case "$1" in
        --screenshots) SCREENSHOTS=1 ;;
        --snap) DEMO=freecad_snap ;;
        --viewer) DEMO=glfw_viewer ;;
        --) shift; break ;;
        *) echo "usage: $0 [--screenshots] [--viewer] [-- DEMO ARGS...]" >&2; exit 2 ;;
    esac
    shift
done

cd "$ROOT"
cargo build --release
bash scripts/install.sh "$PREFIX" --no-build
cmake -S examples-c -B "$EXAMPLES" -DCMAKE_PREFIX_PATH="$PREFIX" >/dev/null
cmake --build "$EXAMPLES" -j2

XVFB=(xvfb-run -a -s "-screen 0 1280x800x24")
need_xvfb() {
    command -v xvfb-run >/dev/null ||
        { echo "demo.sh: xvfb-run is missing: bash scripts/setup-debian.sh (or make setup)" >&2; exit 1; }
}

if [ "$SCREENSHOTS" = 1 ]; then
    need_xvfb
    mkdir -p docs/images
    for t in vertex edge face motion; do
        "${XVFB[@]}" "$EXAMPLES/glfw_viewer" --script "tests/examples/viewer/$t.script" \
            --screenshot "build/shot.png" --size 1024x640 >/dev/null
        python3 tests/examples/png_check.py compress build/shot.png "docs/images/viewer_$t.png"
    done
    # The snap demo: one image per mode (the test scripts), and the demo run.
    for t in endpoint midpoint center intersection extension demo; do
        "${XVFB[@]}" "$EXAMPLES/freecad_snap" --script "tests/examples/snap/$t.script" \
            --screenshot build/shot.png --size 1024x640 >/dev/null
        name=$t
        [ $t = demo ] && name=model
        python3 tests/examples/png_check.py compress build/shot.png "docs/images/snap_$name.png"
    done
    ls -l docs/images
    exit 0
fi

if [ -n "${DISPLAY:-}" ]; then
    if [ "$DEMO" = freecad_snap ]; then
        echo "demo.sh: starting freecad_snap: move the mouse over the plate to snap, click to add"
        echo "         wire points, ENTER finishes; keys 1-9, 0, O, S toggle snap modes, L the lock;"
        echo "         drag to orbit, middle-drag to pan, wheel to zoom; ESC quits"
    else
        echo "demo.sh: starting glfw_viewer (H toggles the key help, ESC quits)"
    fi
    exec "$EXAMPLES/$DEMO" "$@"
fi

need_xvfb
echo "demo.sh: no \$DISPLAY: one scripted run of $DEMO under xvfb-run"
if [ "$DEMO" = glfw_viewer ]; then
    SCRIPT=tests/examples/demo.script
else
    SCRIPT=tests/examples/snap/demo.script
fi
"${XVFB[@]}" "$EXAMPLES/$DEMO" --script "$SCRIPT" --screenshot build/demo.png --print "$@"
echo "demo.sh: wrote $ROOT/build/demo.png"
