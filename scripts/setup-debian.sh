#!/usr/bin/env bash
# Installs the Debian packages the tests, benchmarks and examples need (idempotent: packages
# already present are not fetched again). Run as root, or with sudo available.
set -euo pipefail

PACKAGES=(
    # C conformance tests, install and consumer tests
    build-essential cmake pkg-config valgrind binutils make python3
    # comparison systems in pickcube-bench
    libembree-dev libcgal-dev libgmp-dev libmpfr-dev
    # examples: meshes through OpenMesh, windows through GLFW under a virtual display
    libopenmesh-dev libglfw3-dev libgl-dev libgl1-mesa-dri xvfb xauth
    # C# / Unity binding tests under Mono
    mono-mcs mono-runtime
)

missing=()
for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
    echo "setup-debian: all ${#PACKAGES[@]} packages present"
    exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "setup-debian: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
