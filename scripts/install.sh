#!/usr/bin/env bash
# Installs the pickcube C library into a prefix:
#
#   PREFIX/include/pickcube.h
#   PREFIX/lib/libpickcube.so.X.Y.Z, libpickcube.so.X -> .so.X.Y.Z, libpickcube.so -> .so.X
#   PREFIX/lib/libpickcube.a
#   PREFIX/lib/pkgconfig/pickcube.pc          (shared; --static adds the system libraries)
#   PREFIX/lib/pkgconfig/pickcube-static.pc   (links libpickcube.a explicitly)
#   PREFIX/lib/cmake/pickcube/pickcubeConfig.cmake, pickcubeConfigVersion.cmake
#     (targets pickcube::pickcube and pickcube::pickcube_static)
#
# Usage: scripts/install.sh PREFIX [--no-build]
#   --no-build  install what `cargo build --release` already produced in target/release.
# Environment: CARGO (default cargo), CARGO_TARGET_DIR (default ./target).
set -euo pipefail

usage() { echo "usage: $0 PREFIX [--no-build]" >&2; exit 2; }
[ $# -ge 1 ] || usage
PREFIX=$1
shift
BUILD=1
for arg in "$@"; do
    case "$arg" in
        --no-build) BUILD=0 ;;
        *) usage ;;
    esac
done

ROOT=$(cd "$(dirname "$0")/.." && pwd)
TARGET_DIR=${CARGO_TARGET_DIR:-$ROOT/target}
RELEASE=$TARGET_DIR/release

if [ "$BUILD" = 1 ]; then
    (cd "$ROOT" && "${CARGO:-cargo}" build --release --lib)
fi

VERSION=$(sed -n 's/^version *= *"\([0-9][0-9.]*\)".*/\1/p' "$ROOT/Cargo.toml" | head -n 1)
[ -n "$VERSION" ] || { echo "install.sh: cannot read the version from Cargo.toml" >&2; exit 1; }
MAJOR=${VERSION%%.*}

# The system libraries a Rust staticlib needs on Linux, as reported by
# `rustc --print native-static-libs` for this crate (std's dependencies, not ours).
NATIVE_STATIC_LIBS="-lgcc_s -lutil -lrt -lpthread -lm -ldl -lc"

for f in libpickcube.so libpickcube.a; do
    [ -f "$RELEASE/$f" ] || { echo "install.sh: $RELEASE/$f is missing (build first)" >&2; exit 1; }
done
[ -f "$ROOT/include/pickcube.h" ] || { echo "install.sh: include/pickcube.h is missing" >&2; exit 1; }

mkdir -p "$PREFIX/include" "$PREFIX/lib/pkgconfig" "$PREFIX/lib/cmake/pickcube"
PREFIX=$(cd "$PREFIX" && pwd)

install -m 0644 "$ROOT/include/pickcube.h" "$PREFIX/include/pickcube.h"
install -m 0755 "$RELEASE/libpickcube.so" "$PREFIX/lib/libpickcube.so.$VERSION"
ln -sfn "libpickcube.so.$VERSION" "$PREFIX/lib/libpickcube.so.$MAJOR"
ln -sfn "libpickcube.so.$MAJOR" "$PREFIX/lib/libpickcube.so"
install -m 0644 "$RELEASE/libpickcube.a" "$PREFIX/lib/libpickcube.a"

substitute() {
    sed -e "s|@VERSION@|$VERSION|g" \
        -e "s|@MAJOR@|$MAJOR|g" \
        -e "s|@NATIVE_STATIC_LIBS@|$NATIVE_STATIC_LIBS|g" \
        -e "s|@CMAKE_NATIVE_STATIC_LIBS@|$(echo "$NATIVE_STATIC_LIBS" | sed 's/-l//g; s/ /;/g')|g" \
        "$1" > "$2"
}
substitute "$ROOT/pkgconfig/pickcube.pc.in" "$PREFIX/lib/pkgconfig/pickcube.pc"
substitute "$ROOT/pkgconfig/pickcube-static.pc.in" "$PREFIX/lib/pkgconfig/pickcube-static.pc"
substitute "$ROOT/cmake/pickcubeConfig.cmake.in" "$PREFIX/lib/cmake/pickcube/pickcubeConfig.cmake"
substitute "$ROOT/cmake/pickcubeConfigVersion.cmake.in" \
    "$PREFIX/lib/cmake/pickcube/pickcubeConfigVersion.cmake"

echo "installed pickcube $VERSION into $PREFIX"
