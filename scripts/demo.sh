#!/usr/bin/env bash
# The README's first command (`make demo`): builds the library, installs it into build/prefix,
# builds the C/C++ examples against the installed package, and runs the demo:
#   - with a display ($DISPLAY set): the interactive window;
#   - without one: one scripted run under xvfb-run that writes build/demo.png and prints the
#     results.
# The demo is glfw_viewer (picking) until freecad_snap is wired to the snapping C ABI.
#
# Usage: scripts/demo.sh [--screenshots] [--snap] [-- DEMO ARGS...]
#   --screenshots  regenerate the documentation images in docs/images/ (needs xvfb-run)
#   --snap         run freecad_snap (the snapping demo) instead of the viewer
set -euo pipefail

ROOT=$(cd "$(dirname "$0")/.." && pwd)
PREFIX=$ROOT/build/prefix
EXAMPLES=$ROOT/build/examples
SCREENSHOTS=0
DEMO=glfw_viewer
while [ $# -gt 0 ]; do
    case "$1" in
        --screenshots) SCREENSHOTS=1 ;;
        --snap) DEMO=freecad_snap ;;
        --) shift; break ;;
        *) echo "usage: $0 [--screenshots] [--snap] [-- DEMO ARGS...]" >&2; exit 2 ;;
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
    "${XVFB[@]}" "$EXAMPLES/freecad_snap" --script tests/examples/snap/plumbing.script \
        --screenshot build/shot.png --size 1024x640 >/dev/null
    python3 tests/examples/png_check.py compress build/shot.png docs/images/snap_model.png
    ls -l docs/images
    exit 0
fi

if [ -n "${DISPLAY:-}" ]; then
    echo "demo.sh: starting $DEMO (H toggles the key help, ESC quits)"
    exec "$EXAMPLES/$DEMO" "$@"
fi

need_xvfb
echo "demo.sh: no \$DISPLAY: one scripted run of $DEMO under xvfb-run"
if [ "$DEMO" = glfw_viewer ]; then
    SCRIPT=tests/examples/demo.script
else
    SCRIPT=tests/examples/snap/plumbing.script
fi
"${XVFB[@]}" "$EXAMPLES/$DEMO" --script "$SCRIPT" --screenshot build/demo.png --print "$@"
echo "demo.sh: wrote $ROOT/build/demo.png"
