#!/usr/bin/env bash
# Tests of the C/C++ examples in examples-c/, built the way a user builds them: against the
# installed package (find_package(pickcube CONFIG) in build/prefix, made by scripts/install.sh).
#
#   minimal         runs, and its output matches tests/examples/minimal.expected
#   openmesh_pick   the expected hits on the fixtures in OBJ, OFF, STL and PLY
#                   (tests/examples/fixtures/*.queries -> *.expected)
#   glfw_viewer     scripted runs under Xvfb (Mesa software OpenGL): the --print lines match
#                   tests/examples/viewer/*.expected, and in the screenshots the highlight of the
#                   expected pick (magenta vertex square, cyan edge, yellow face) is drawn at the
#                   pixel where an independent projection of the picked point lands
#   freecad_snap    scripted runs under Xvfb on the built-in plate (tests/examples/snap/*.script):
#                   the --print lines have the expected snap modes, points and guides
#                   (*.expected, within a tolerance), and in the screenshots the marker of the
#                   expected mode (square endpoint, triangle midpoint, circle centre, cross
#                   intersection, plus extension, perpendicular sign) is drawn where an
#                   independent projection of the expected point lands, with the dotted guide
#                   line or circle where the expected guide projects; the wire through the
#                   clicked snaps; the scripted `make demo` run (snap/demo.script); a run on a
#                   mesh file (fixtures/cube_quads.obj); plus the plumbing run (toolbar keys,
#                   lock off: no marker)
#
# Usage: scripts/test-examples.sh [--no-build]   (--no-build: use the installed build/prefix)
# Prints "N passed, M failed" last; exits non-zero when anything failed.
set -uo pipefail

ROOT=$(cd "$(dirname "$0")/.." && pwd)
PREFIX=$ROOT/build/prefix
BUILD=$ROOT/build/examples-test
OUT=$BUILD/out
TESTS=$ROOT/tests/examples
CHECK="python3 $TESTS/png_check.py"
XVFB=(xvfb-run -a -s "-screen 0 1280x800x24")

if [ "${1:-}" != "--no-build" ]; then
    (cd "$ROOT" && cargo build --release) || { echo "cargo build failed"; echo "0 passed, 1 failed"; exit 1; }
    bash "$ROOT/scripts/install.sh" "$PREFIX" --no-build >/dev/null ||
        { echo "install failed"; echo "0 passed, 1 failed"; exit 1; }
fi
if ! cmake -S "$ROOT/examples-c" -B "$BUILD" -DCMAKE_PREFIX_PATH="$PREFIX" >"$BUILD.configure.log" 2>&1 ||
   ! cmake --build "$BUILD" -j2 >"$BUILD.build.log" 2>&1; then
    cat "$BUILD.configure.log" "$BUILD.build.log" 2>/dev/null | tail -30
    echo "0 passed, 1 failed"
    exit 1
fi
if grep -q 'warning:' "$BUILD.build.log"; then
    grep 'warning:' "$BUILD.build.log"
    echo "0 passed, 1 failed (compiler warnings)"
    exit 1
fi
mkdir -p "$OUT"
command -v xvfb-run >/dev/null || { echo "xvfb-run missing (bash scripts/setup-debian.sh)"; echo "0 passed, 1 failed"; exit 1; }

PASSED=0
FAILED=0
pass() { PASSED=$((PASSED + 1)); echo "ok   $1"; }
fail() { FAILED=$((FAILED + 1)); echo "FAIL $1"; [ -n "${2:-}" ] && echo "$2" | sed 's/^/     /'; }

# --- minimal -----------------------------------------------------------------------------
if "$BUILD/minimal" >"$OUT/minimal.txt" 2>&1; then
    d=$(diff <(grep -v '^stats' "$OUT/minimal.txt") "$TESTS/minimal.expected")
    [ -z "$d" ] && pass "minimal: output" || fail "minimal: output" "$d"
    grep -q '^stats      picks 11, ' "$OUT/minimal.txt" && pass "minimal: statistics line" ||
        fail "minimal: statistics line" "$(grep '^stats' "$OUT/minimal.txt")"
else
    fail "minimal: exit status" "$(cat "$OUT/minimal.txt")"
fi

# --- openmesh_pick on the fixtures ---------------------------------------------------------
if [ -x "$BUILD/openmesh_pick" ]; then
    for spec in cube_quads.obj:0.1 hexagon_prism.off:0.05 pyramid.stl:0.05 two_quads.ply:0.05; do
        f=${spec%%:*}
        dist=${spec##*:}
        if "$BUILD/openmesh_pick" --distance "$dist" "$TESTS/fixtures/$f" \
            <"$TESTS/fixtures/$f.queries" >"$OUT/$f.txt" 2>"$OUT/$f.err"; then
            d=$(diff "$OUT/$f.txt" "$TESTS/fixtures/$f.expected")
            [ -z "$d" ] && pass "openmesh_pick: $f" || fail "openmesh_pick: $f" "$d"
        else
            fail "openmesh_pick: $f (exit status)" "$(cat "$OUT/$f.err")"
        fi
    done
    # Queries on the command line give the same lines as on stdin.
    line=$("$BUILD/openmesh_pick" --distance 0.1 "$TESTS/fixtures/cube_quads.obj" pick 1.05 1 1 2>/dev/null)
    [ "$line" = "$(head -n 1 "$TESTS/fixtures/cube_quads.obj.expected")" ] &&
        pass "openmesh_pick: command-line query" || fail "openmesh_pick: command-line query" "$line"
    # A quad is one face: every point of the top quad reports face 1.
    faces=$(grep -c -- '-> face 1 ' "$OUT/cube_quads.obj.txt")
    [ "$faces" -ge 3 ] && pass "openmesh_pick: quad fan triangles are one face" ||
        fail "openmesh_pick: quad fan triangles are one face" "$faces lines with face 1"
    "$BUILD/openmesh_pick" "$TESTS/fixtures/missing.obj" pick 0 0 0 >/dev/null 2>&1 &&
        fail "openmesh_pick: missing file is an error" || pass "openmesh_pick: missing file is an error"
else
    fail "openmesh_pick: not built (OpenMesh missing?)"
fi

# --- glfw_viewer -----------------------------------------------------------------------------
CAMERA="-60,30,7,0,0,0.5,45"
W=1024
H=640
proj() { $CHECK project "$CAMERA" $W $H "$@"; }
# Screenshot checks (tests/examples/png_check.py).
shot() { # label, check args...
    local label=$1
    shift
    local msg
    if msg=$($CHECK "$@" 2>&1); then pass "$label"; else fail "$label" "$msg"; fi
}

run_viewer() { # name -> OUT/viewer_name.png, OUT/viewer_name.txt
    "${XVFB[@]}" "$BUILD/glfw_viewer" --script "$TESTS/viewer/$1.script" \
        --screenshot "$OUT/viewer_$1.png" --print --size ${W}x${H} >"$OUT/viewer_$1.txt" 2>"$OUT/viewer_$1.err"
}

if [ -x "$BUILD/glfw_viewer" ]; then
    for t in vertex face edge filter motion stats; do
        if run_viewer $t; then
            if [ $t = stats ]; then
                got=$(sed 's/ exact [0-9]*//; s/ nodes [0-9]*$//' "$OUT/viewer_$t.txt")
            else
                got=$(cat "$OUT/viewer_$t.txt")
            fi
            d=$(diff <(echo "$got") "$TESTS/viewer/$t.expected")
            [ -z "$d" ] && pass "glfw_viewer $t: --print output" || fail "glfw_viewer $t: --print output" "$d"
        else
            fail "glfw_viewer $t: scripted run" "$(cat "$OUT/viewer_$t.err")"
        fi
    done
    # Screenshots: the highlight sits where the picked point projects.
    shot "glfw_viewer vertex: magenta square on corner (0.5, 0.5, 1)" \
        marker "$OUT/viewer_vertex.png" FF00FF $(proj 0.5 0.5 1) 1.5 100
    shot "glfw_viewer vertex: no edge or face highlight" absent "$OUT/viewer_vertex.png" 00FFFF
    shot "glfw_viewer face: yellow top face under the click (512, 270)" \
        pixel "$OUT/viewer_face.png" FFC800 512 270 2
    shot "glfw_viewer face: yellow face centred near (0, 0, 1)" \
        marker "$OUT/viewer_face.png" FFC800 $(proj 0 0 1) 6 500
    shot "glfw_viewer edge: cyan edge through (0.5, 0, 1)" \
        marker "$OUT/viewer_edge.png" 00FFFF $(proj 0.5 0 1) 3 40
    shot "glfw_viewer edge: no vertex marker" absent "$OUT/viewer_edge.png" FF00FF
    shot "glfw_viewer motion: magenta square on the raised pyramid apex" \
        marker "$OUT/viewer_motion.png" FF00FF $(proj -2.2 0 1.2805) 1.5 100
    hits=$(sed -n 's/.*cache_hits \([0-9]*\).*/\1/p' "$OUT/viewer_stats.txt")
    [ "${hits:-0}" -gt 0 ] && pass "glfw_viewer stats: coherence cache hits ($hits)" ||
        fail "glfw_viewer stats: coherence cache hits" "$(cat "$OUT/viewer_stats.txt")"
else
    fail "glfw_viewer: not built (GLFW or OpenGL missing?)"
fi

# --- freecad_snap --------------------------------------------------------------------------
SNAPCAM="-70,40,9,3,2,0.5,45" # the scripts' `camera -70 40 9 3 2 0.5` (fov 45)
sproj() { $CHECK project "$SNAPCAM" $W $H "$@"; }
MARKER=FF6A00 # freecad_snap's snap marker colour
GUIDE=FFFF80  # its dotted guides
run_snap() { # name [MESHFILE] -> OUT/snap_name.png, OUT/snap_name.txt
    "${XVFB[@]}" "$BUILD/freecad_snap" ${2:+"$2"} --script "$TESTS/snap/$1.script" \
        --screenshot "$OUT/snap_$1.png" --print --size ${W}x${H} >"$OUT/snap_$1.txt" 2>"$OUT/snap_$1.err"
}
if [ -x "$BUILD/freecad_snap" ]; then
    SNAPS_RAN=""
    for t in endpoint midpoint center intersection extension polyline demo; do
        if run_snap $t; then
            SNAPS_RAN="$SNAPS_RAN $t"
            shot "freecad_snap $t: --print modes and points" snaps "$OUT/snap_$t.txt" "$TESTS/snap/$t.expected"
        else
            fail "freecad_snap $t: scripted run" "$(cat "$OUT/snap_$t.err")"
        fi
    done
    if [ -x "$BUILD/openmesh_pick" ]; then # freecad_snap reads mesh files through OpenMesh
        if run_snap mesh "$TESTS/fixtures/cube_quads.obj"; then
            SNAPS_RAN="$SNAPS_RAN mesh"
            shot "freecad_snap on cube_quads.obj: --print modes and points" \
                snaps "$OUT/snap_mesh.txt" "$TESTS/snap/mesh.expected"
            shot "freecad_snap on cube_quads.obj: triangle marker on the edge midpoint (0.5, 0, 1)" \
                shape "$OUT/snap_mesh.png" $MARKER $($CHECK project -70,40,4,0.5,0.5,0.5,45 $W $H 0.5 0 1) 1.5 triangle
        else
            fail "freecad_snap on cube_quads.obj: scripted run" "$(cat "$OUT/snap_mesh.err")"
        fi
    fi
    ran() { case " $SNAPS_RAN " in *" $1 "*) return 0 ;; esac; return 1; }
    if ran endpoint; then
        shot "freecad_snap endpoint: square marker on the corner (6, 0, 1)" \
            shape "$OUT/snap_endpoint.png" $MARKER $(sproj 6 0 1) 1.5 square
        shot "freecad_snap endpoint: no guide" absent "$OUT/snap_endpoint.png" $GUIDE
    fi
    ran midpoint && shot "freecad_snap midpoint: triangle marker on (6, 2, 1)" \
        shape "$OUT/snap_midpoint.png" $MARKER $(sproj 6 2 1) 1.5 triangle
    if ran center; then
        shot "freecad_snap center: circle marker on the hole centre (4.5, 2, 1)" \
            shape "$OUT/snap_center.png" $MARKER $(sproj 4.5 2 1) 1.5 circle
        shot "freecad_snap center: dotted circle guide along the hole's top edge" \
            circle3d "$SNAPCAM" $W $H "$OUT/snap_center.png" $GUIDE 4.5 2 1 0 0 1 0.6 2.5 0.6
    fi
    ran intersection && shot "freecad_snap intersection: cross marker on (3.2, 0, 1)" \
        shape "$OUT/snap_intersection.png" $MARKER $(sproj 3.2 0 1) 1.5 cross
    if ran extension; then
        shot "freecad_snap extension: plus marker on (6.8, 0, 1)" \
            shape "$OUT/snap_extension.png" $MARKER $(sproj 6.8 0 1) 2 plus
        shot "freecad_snap extension: dotted guide from the edge's end (6, 0, 1)" \
            line "$OUT/snap_extension.png" $GUIDE $(sproj 6 0 1) $(sproj 6.7 0 1) 2 0.6
    fi
    if ran polyline; then
        shot "freecad_snap polyline: perpendicular marker on (3.2, 2, 1)" \
            shape "$OUT/snap_polyline.png" $MARKER $(sproj 3.2 2 1) 1.5 perpendicular
        shot "freecad_snap polyline: dotted guide from the last point (6, 2, 1)" \
            line "$OUT/snap_polyline.png" $GUIDE $(sproj 5.8 2 1) $(sproj 3.4 2 1) 2 0.6
        shot "freecad_snap polyline: wire drawn through the snapped points (6, 0, 1)-(6, 2, 1)" \
            line "$OUT/snap_polyline.png" FFFFFF $(sproj 6 0 1) $(sproj 6 2 1) 1.5 0.95
    fi
    if "${XVFB[@]}" "$BUILD/freecad_snap" --script "$TESTS/snap/plumbing.script" \
        --screenshot "$OUT/snap_plumbing.png" --print --size ${W}x${H} \
        >"$OUT/snap_plumbing.txt" 2>"$OUT/snap_plumbing.err"; then
        pass "freecad_snap: scripted run"
        n=$(wc -l <"$OUT/snap_plumbing.txt")
        [ "$n" -eq "$(grep -c '^\(mouse\|click\)' "$TESTS/snap/plumbing.script")" ] &&
            pass "freecad_snap: one --print line per event" ||
            fail "freecad_snap: one --print line per event" "$(cat "$OUT/snap_plumbing.txt")"
        # The script ends with the lock off: the toolbar buttons are drawn grey.
        shot "freecad_snap: screenshot shows the toolbar with the lock off" \
            pixel "$OUT/snap_plumbing.png" 404040 20 15 10
        shot "freecad_snap: no snap marker with the lock off" absent "$OUT/snap_plumbing.png" FF6A00
    else
        fail "freecad_snap: scripted run" "$(cat "$OUT/snap_plumbing.err")"
    fi
    if "$BUILD/freecad_snap" "$TESTS/fixtures/missing.obj" --script /dev/null >/dev/null 2>&1; then
        fail "freecad_snap: missing mesh file is an error"
    else
        pass "freecad_snap: missing mesh file is an error"
    fi
else
    fail "freecad_snap: not built"
fi

echo "$PASSED passed, $FAILED failed"
[ "$FAILED" -eq 0 ]
