#!/usr/bin/env bash
# Stages the header and this machine's build of the library into the Unreal plugin's external
# module (bindings/unreal/Pickcube/Source/ThirdParty/PickcubeLibrary/{include,lib/Linux}).
# Other platforms' binaries are copied by hand (see PickcubeLibrary.Build.cs for the layout).
# Usage: bash bindings/tools/stage_unreal.sh   (after cargo build --release)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
DST=$ROOT/bindings/unreal/Pickcube/Source/ThirdParty/PickcubeLibrary
mkdir -p "$DST/include" "$DST/lib/Linux"
cp "$ROOT/include/pickcube.h" "$DST/include/"
cp "${CARGO_TARGET_DIR:-$ROOT/target}/release/libpickcube.a" "$DST/lib/Linux/"
echo "staged pickcube.h and lib/Linux/libpickcube.a into $DST"
