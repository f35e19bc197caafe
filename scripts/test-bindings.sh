#!/usr/bin/env bash
# The language bindings' test suite (bindings/):
#
#   1. installs the library into a temporary prefix (scripts/install.sh; reuses
#      target/release with --no-build when it is there, else runs cargo build --release);
#   2. the C reference transcript (bindings/tests/reference.c);
#   3. C++: bindings/cpp/tests/test_pickcube_hpp.cpp as C++17 and C++20 with -Wall -Wextra
#      -Werror -pedantic (g++, and clang++ when present), once with -fno-exceptions, once
#      under AddressSanitizer + UBSan, once under valgrind; each transcript equals C's;
#   4. C#: gen_csharp.py --check (the committed declarations match include/pickcube.h), the
#      Mono tests (layout, every function, transcript equal to C's, exceptions), and a
#      run-time trace showing every header function entered;
#   5. Unity: the package's binding copy is current, the package compiles against stub
#      UnityEngine types (and with UNITY_IOS, importing from "__Internal"), the hand picker
#      runs under Mono; package.json and the .asmdef are valid JSON;
#   6. Unreal: the conversion tests (plain C++17), the Build.cs files compiled and
#      instantiated against stub UnrealBuildTool types, the .uplugin is valid JSON.
#
# Prints one line per step and ends with "N passed, M failed"; exits non-zero on failure.
# Needs: gcc, g++, python3, valgrind, mono-mcs, mono-runtime (Debian: apt-get install
# mono-mcs mono-runtime; mono-devel is not needed). clang++ is optional.
# Usage: bash scripts/test-bindings.sh   Environment: CARGO, CC, CXX, KEEP_WORK=1.
set -u

ROOT=$(cd "$(dirname "$0")/.." && pwd)
CC=${CC:-gcc}
CXX=${CXX:-g++}
CARGO=${CARGO:-cargo}
TARGET_DIR=${CARGO_TARGET_DIR:-$ROOT/target}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/pickcube-test-bindings.XXXXXX")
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

# ---------------------------------------------------------------- library
if [ -f "$TARGET_DIR/release/libpickcube.so" ] && [ -f "$TARGET_DIR/release/libpickcube.a" ]; then
    run install bash "$ROOT/scripts/install.sh" "$PREFIX" --no-build
else
    run build bash -c "cd '$ROOT' && '$CARGO' build --release --lib"
    run install bash "$ROOT/scripts/install.sh" "$PREFIX" --no-build
fi
if [ "$FAILED" -ne 0 ]; then finish; fi
export LD_LIBRARY_PATH="$PREFIX/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
INC="-I$PREFIX/include"
LIBS="-L$PREFIX/lib -lpickcube"
HAVE_MONO=1
command -v mcs >/dev/null 2>&1 && command -v mono >/dev/null 2>&1 || HAVE_MONO=0

# The bindings' transcripts must equal the C reference's byte for byte.
REF=$WORK/reference.txt

# ---------------------------------------------------------------- C reference
run c-reference bash -c "$CC -std=c99 -Wall -Wextra -Werror -pedantic $INC '$ROOT/bindings/tests/reference.c' $LIBS -lm -o '$BIN/reference' && '$BIN/reference' > '$WORK/reference.txt' && grep -q '^end$' '$WORK/reference.txt'"

# ---------------------------------------------------------------- C++
HPP_SRC=$ROOT/bindings/cpp/tests/test_pickcube_hpp.cpp
HPP_FLAGS="-Wall -Wextra -Werror -pedantic $INC -I$ROOT/bindings/cpp"
cpp_case() {  # NAME COMPILER FLAGS...
    local name=$1 cxx=$2
    shift 2
    run "$name" bash -c "$cxx $* $HPP_FLAGS '$HPP_SRC' $LIBS -ldl -o '$BIN/$name' && '$BIN/$name' '$WORK/$name.txt' && cmp '$REF' '$WORK/$name.txt'"
}
cpp_case cpp17 "$CXX" -std=c++17
cpp_case cpp20 "$CXX" -std=c++20
cpp_case cpp17-no-exceptions "$CXX" -std=c++17 -fno-exceptions
cpp_case cpp20-asan-ubsan "$CXX" -std=c++20 -g -fsanitize=address,undefined -fno-sanitize-recover=all
if command -v clang++ >/dev/null 2>&1; then
    cpp_case cpp20-clang clang++ -std=c++20
    cpp_case cpp17-clang-no-exceptions clang++ -std=c++17 -fno-exceptions
fi
run cpp17-valgrind valgrind -q --error-exitcode=9 --leak-check=full \
    --errors-for-leak-kinds=definite,indirect "$BIN/cpp17" /dev/null

# ---------------------------------------------------------------- C#
CS=$ROOT/bindings/csharp
run csharp-generated-current python3 "$ROOT/bindings/tools/gen_csharp.py" --check
MCS="mcs -langversion:7.2 -unsafe -warnaserror+"
if [ "$HAVE_MONO" = 1 ]; then
    run csharp-mono bash -c "$MCS -out:'$BIN/TestPickcube.exe' '$CS/Pickcube.Native.g.cs' '$CS/Pickcube.cs' '$CS/tests/TestPickcube.cs' && mono --debug '$BIN/TestPickcube.exe' '$WORK/csharp.txt' && cmp '$REF' '$WORK/csharp.txt'"
    # Independent of the test's own bookkeeping: Mono's tracer lists every native wrapper
    # entered; each function prototype of the header must be among them.
    run csharp-every-function-entered bash -c "
        mono --trace=T:Pickcube.Native.Api '$BIN/TestPickcube.exe' /dev/null 2>&1 |
            grep -o 'managed-to-native) Pickcube.Native.Api:pickcube_[a-z0-9_]*' | sed 's/.*Api://' | sort -u > '$WORK/entered.txt'
        tr '\n' ' ' < '$ROOT/include/pickcube.h' | grep -o 'pickcube_[a-z0-9_]*(' | tr -d '(' | sort -u > '$WORK/header-functions.txt'
        missing=\$(comm -23 '$WORK/header-functions.txt' '$WORK/entered.txt')
        echo \"header functions: \$(wc -l < '$WORK/header-functions.txt'), entered: \$(wc -l < '$WORK/entered.txt')\"
        [ -z \"\$missing\" ] || { echo \"never entered: \$missing\"; exit 1; }"
else
    echo "mono/mcs missing (apt-get install mono-mcs mono-runtime): C# and Unity runs count as failures"
    run csharp-mono false
fi

# ---------------------------------------------------------------- Unity
U=$ROOT/bindings/unity
UP=$U/com.pickcube.unity
run unity-binding-copy-current bash "$ROOT/bindings/tools/sync_unity.sh" --check
run unity-json bash -c "python3 -m json.tool '$UP/package.json' >/dev/null && python3 -m json.tool '$UP/Runtime/Pickcube.Unity.asmdef' >/dev/null"
if [ "$HAVE_MONO" = 1 ]; then
    UNITY_SRC="'$U/tests/UnityEngine.cs' '$UP'/Runtime/*.cs '$UP'/Runtime/Binding/*.cs"
    run unity-compile-stubs bash -c "$MCS -target:library -out:'$BIN/Pickcube.Unity.dll' $UNITY_SRC"
    run unity-compile-ios-internal bash -c "$MCS -define:UNITY_IOS -out:'$BIN/LibNameIos.exe' $UNITY_SRC '$U/tests/LibName.cs' && mono '$BIN/LibNameIos.exe' __Internal"
    run unity-hand-picker-mono bash -c "$MCS -out:'$BIN/PickerRunner.exe' $UNITY_SRC '$U/tests/PickerRunner.cs' && mono --debug '$BIN/PickerRunner.exe'"
fi

# ---------------------------------------------------------------- Unreal
UE=$ROOT/bindings/unreal
run unreal-conversions bash -c "$CXX -std=c++17 -Wall -Wextra -Werror -pedantic -I'$UE/Pickcube/Source/Pickcube/Public' $INC '$UE/tests/test_conversions.cpp' $LIBS -o '$BIN/test_conversions' && '$BIN/test_conversions'"
run unreal-uplugin-json python3 -m json.tool "$UE/Pickcube/Pickcube.uplugin"
if [ "$HAVE_MONO" = 1 ]; then
    run unreal-build-cs bash -c "mcs -warnaserror+ -out:'$BIN/BuildRules.exe' '$UE/tests/UnrealBuildTool.cs' '$UE/Pickcube/Source/ThirdParty/PickcubeLibrary/PickcubeLibrary.Build.cs' '$UE/Pickcube/Source/Pickcube/Pickcube.Build.cs' && mono '$BIN/BuildRules.exe'"
fi

finish
