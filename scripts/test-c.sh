#!/usr/bin/env bash
# The C interface test suite, end to end:
#
#   1. builds the library (cargo build --release) and installs it into a temporary prefix
#      (scripts/install.sh), checks the SONAME, the exported symbols and the header;
#   2. builds the C conformance tests in tests/c as C99 and C11 with
#      -Wall -Wextra -Werror -pedantic (and test_cxx.cpp as C++17), links each once against
#      the shared and once against the static library, and runs them;
#   3. runs them again under AddressSanitizer + UBSan (the test binary is instrumented; the
#      library is the normal release build) and under valgrind (errors and definite/indirect
#      leaks fail);
#   4. builds and runs tests/consumer against the installed prefix, with CMake
#      find_package(pickcube CONFIG) and with pkg-config.
#
# Prints one line per run and ends with "N passed, M failed"; exits non-zero on any failure.
#
# Usage: bash scripts/test-c.sh [--no-build]
#   --no-build  use the existing target/release build (skip cargo build).
# Environment: CC (gcc), CXX (g++), CARGO (cargo), KEEP_WORK=1 keeps the work directory.
# Needs: gcc, g++, cmake, pkg-config, valgrind, binutils (readelf, nm); clang is optional.
set -u

ROOT=$(cd "$(dirname "$0")/.." && pwd)
CC=${CC:-gcc}
CXX=${CXX:-g++}
CARGO=${CARGO:-cargo}
BUILD=1
for arg in "$@"; do
    case "$arg" in
        --no-build) BUILD=0 ;;
        *) echo "usage: $0 [--no-build]" >&2; exit 2 ;;
    esac
done

WORK=$(mktemp -d "${TMPDIR:-/tmp}/pickcube-test-c.XXXXXX")
PREFIX=$WORK/prefix
LOGS=$WORK/logs
BIN=$WORK/bin
mkdir -p "$LOGS" "$BIN"

PASSED=0
FAILED=0
FAILED_NAMES=()

finish() {
    if [ "$FAILED" -ne 0 ]; then
        echo "failed: ${FAILED_NAMES[*]}"
        echo "logs kept in $LOGS"
    elif [ "${KEEP_WORK:-0}" = 1 ]; then
        echo "work directory kept: $WORK"
    else
        rm -rf "$WORK"
    fi
    echo "$PASSED passed, $FAILED failed"
    [ "$FAILED" -eq 0 ]
    exit $?
}

# run NAME COMMAND...: runs a step, counts it, shows its log on failure.
run() {
    local name=$1
    shift
    local log="$LOGS/$name.log"
    if "$@" >"$log" 2>&1; then
        PASSED=$((PASSED + 1))
        echo "PASS $name"
    else
        FAILED=$((FAILED + 1))
        FAILED_NAMES+=("$name")
        echo "FAIL $name"
        tail -n 40 "$log" | sed 's/^/    /'
    fi
}

# ---------------------------------------------------------------- build and install
if [ "$BUILD" = 1 ]; then
    run build bash -c "cd '$ROOT' && '$CARGO' build --release --lib"
    if [ "$FAILED" -ne 0 ]; then finish; fi
fi
run install bash "$ROOT/scripts/install.sh" "$PREFIX" --no-build
if [ "$FAILED" -ne 0 ]; then finish; fi

VERSION=$(sed -n 's/^version *= *"\([0-9][0-9.]*\)".*/\1/p' "$ROOT/Cargo.toml" | head -n 1)
MAJOR=${VERSION%%.*}
LIBDIR=$PREFIX/lib
INCDIR=$PREFIX/include
STATIC_LIBS="-lgcc_s -lutil -lrt -lpthread -lm -ldl -lc"

check_soname() {
    readelf -d "$LIBDIR/libpickcube.so.$VERSION" | tee /dev/stderr |
        grep -q "Library soname: \[libpickcube.so.$MAJOR\]"
}
run soname check_soname

check_exports() {
    local others
    nm -D --defined-only "$LIBDIR/libpickcube.so" | awk '{print $NF}' | sort > "$WORK/exports.txt"
    others=$(grep -v '^pickcube_' "$WORK/exports.txt" || true)
    echo "$(wc -l < "$WORK/exports.txt") exported symbols"
    if [ -n "$others" ]; then
        echo "symbols outside the pickcube_ namespace:"
        echo "$others"
        return 1
    fi
    # Every exported function is declared in the header and vice versa.
    grep -o 'pickcube_[a-z0-9_]*(' "$INCDIR/pickcube.h" | tr -d '(' | sort -u > "$WORK/declared.txt"
    diff "$WORK/exports.txt" "$WORK/declared.txt"
}
run exported-symbols check_exports

CBINDGEN=$(command -v cbindgen || echo "$HOME/.cargo/bin/cbindgen")
if [ -x "$CBINDGEN" ]; then
    run header-up-to-date bash -c "cd '$ROOT' && '$CBINDGEN' --quiet --config cbindgen.toml \
        --crate pickcube --output include/pickcube.h --verify"
fi
if command -v clang >/dev/null 2>&1; then
    run header-clang-c99-weverything clang -std=c99 -Weverything -Werror -Wno-unused-macros \
        -x c -fsyntax-only "$INCDIR/pickcube.h"
    run header-clang-cxx17-weverything clang++ -std=c++17 -Weverything -Werror \
        -Wno-unused-macros -Wno-c++98-compat -x c++ -fsyntax-only "$INCDIR/pickcube.h"
fi

# ---------------------------------------------------------------- conformance tests
WARN="-Wall -Wextra -Werror -pedantic"
SAN="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
# --fair-sched=yes hands valgrind's one running thread over in turn: without it the threads
# test's pickers, which loop on picks until the editing thread has made its commits, starved
# that thread and the run took 10 minutes instead of 2 seconds on some machines.
VALGRIND="valgrind --fair-sched=yes --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite,indirect"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:halt_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"

# build_c OUT STD LINK [EXTRA FLAGS...]: compiles and links one test program.
build_c() {
    local src=$1 out=$2 std=$3 link=$4
    shift 4
    local libs
    if [ "$link" = shared ]; then
        libs="-L$LIBDIR -lpickcube -Wl,-rpath,$LIBDIR"
    else
        libs="$LIBDIR/libpickcube.a $STATIC_LIBS"
    fi
    # shellcheck disable=SC2086
    "$CC" -std="$std" $WARN -g -O1 "$@" -I"$INCDIR" -o "$out" "$src" $libs -pthread -lm
}

# build_and_run SRC OUT STD LINK [EXTRA FLAGS...]: builds one test program, then runs it.
build_and_run() {
    local out=$2
    build_c "$@" && echo "built $out" && "$out"
}

C_TESTS="test_api test_picks test_bad_input test_threads test_snap"
for test in $C_TESTS; do
    src="$ROOT/tests/c/$test.c"
    for std in c99 c11; do
        for link in shared static; do
            name="$test-$std-$link"
            run "$name" build_and_run "$src" "$BIN/$name" "$std" "$link"
        done
    done
    for link in shared static; do
        name="$test-c11-$link-asan-ubsan"
        run "$name" build_and_run "$src" "$BIN/$name" c11 "$link" $SAN
        name="$test-c11-$link-valgrind"
        if [ -x "$BIN/$test-c11-$link" ]; then
            # shellcheck disable=SC2086
            run "$name" $VALGRIND "$BIN/$test-c11-$link"
        else
            run "$name" false
        fi
    done
done

build_cxx() {
    local out=$1 link=$2
    local libs
    if [ "$link" = shared ]; then
        libs="-L$LIBDIR -lpickcube -Wl,-rpath,$LIBDIR"
    else
        libs="$LIBDIR/libpickcube.a $STATIC_LIBS"
    fi
    # shellcheck disable=SC2086
    "$CXX" -std=c++17 $WARN -g -I"$INCDIR" -o "$out" "$ROOT/tests/c/test_cxx.cpp" $libs && "$out"
}
run test_cxx-cxx17-shared build_cxx "$BIN/test_cxx-shared" shared
run test_cxx-cxx17-static build_cxx "$BIN/test_cxx-static" static
if [ -x "$BIN/test_cxx-shared" ]; then
    # shellcheck disable=SC2086
    run test_cxx-cxx17-shared-valgrind $VALGRIND "$BIN/test_cxx-shared"
fi

# ---------------------------------------------------------------- consumer project
consumer_cmake() {
    cmake -S "$ROOT/tests/consumer" -B "$WORK/consumer" -DCMAKE_PREFIX_PATH="$PREFIX" \
        -DCMAKE_C_COMPILER="$CC" -DCMAKE_BUILD_TYPE=Release &&
        cmake --build "$WORK/consumer" -- -j2
}
run consumer-cmake-build consumer_cmake
consumer_shared_check() {
    "$WORK/consumer/consumer_shared" &&
        readelf -d "$WORK/consumer/consumer_shared" | grep -q "NEEDED.*\[libpickcube.so.$MAJOR\]"
}
consumer_static_check() {
    "$WORK/consumer/consumer_static" &&
        ! readelf -d "$WORK/consumer/consumer_static" | grep -q "NEEDED.*libpickcube"
}
run consumer-cmake-shared consumer_shared_check
run consumer-cmake-static consumer_static_check

consumer_pkgconfig() {
    local module=$1 out=$2
    local flags
    flags=$(PKG_CONFIG_PATH="$LIBDIR/pkgconfig" pkg-config --cflags --libs "$module") || return 1
    echo "pkg-config $module: $flags"
    # shellcheck disable=SC2086
    "$CC" -std=c99 $WARN -o "$out" "$ROOT/tests/consumer/main.c" $flags &&
        LD_LIBRARY_PATH="$LIBDIR" "$out"
}
run consumer-pkgconfig-shared consumer_pkgconfig pickcube "$BIN/consumer-pkgconfig-shared"
run consumer-pkgconfig-static consumer_pkgconfig pickcube-static "$BIN/consumer-pkgconfig-static"

finish
