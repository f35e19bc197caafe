#!/usr/bin/env bash
# Copies the C# binding (bindings/csharp/Pickcube.Native.g.cs and Pickcube.cs) into the Unity
# package (bindings/unity/com.pickcube.unity/Runtime/Binding/). A Unity package cannot
# reference files outside its folder, so the binding is copied; `--check` fails when the
# copies differ from the originals (run by scripts/test-bindings.sh).
#
# Usage: bash bindings/tools/sync_unity.sh [--check]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
SRC=$ROOT/bindings/csharp
DST=$ROOT/bindings/unity/com.pickcube.unity/Runtime/Binding
status=0
for f in Pickcube.Native.g.cs Pickcube.cs; do
    if [ "${1:-}" = "--check" ]; then
        if ! cmp -s "$SRC/$f" "$DST/$f"; then
            echo "sync_unity.sh --check: $DST/$f differs from $SRC/$f; run bash bindings/tools/sync_unity.sh" >&2
            status=1
        fi
    else
        mkdir -p "$DST"
        cp "$SRC/$f" "$DST/$f"
    fi
done
if [ "${1:-}" = "--check" ] && [ "$status" = 0 ]; then
    echo "sync_unity.sh --check: the Unity package's binding matches bindings/csharp"
fi
exit $status
