# Shared by scripts/demo and scripts/test: install the Debian 12 packages cyclik needs (only the
# missing ones) and the viewer's three.js (npm ci, pinned by viewer/package-lock.json), then
# configure and build into $CYCLIK_BUILD_DIR (default: build).
set -euo pipefail

CYCLIK_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
CYCLIK_BUILD_DIR=${CYCLIK_BUILD_DIR:-$CYCLIK_ROOT/build}
CYCLIK_PACKAGES=(g++ cmake ninja-build pkg-config libeigen3-dev liburdfdom-dev libgtest-dev
                 libgmock-dev libbenchmark-dev liborocos-kdl-dev libfcl-dev libassimp-dev libompl-dev
                 libtinyxml-dev libyaml-cpp-dev bzip2
                 nlohmann-json3-dev python3
                 python3-dev pybind11-dev python3-numpy python3-pytest chromium
                 libopenmpi-dev openmpi-bin libhdf5-dev libpng-dev zlib1g-dev)
# Node and npm for the viewer's three.js: Debian's nodejs and npm unless a node with npm is
# already there (NodeSource's nodejs package brings its own npm and conflicts with Debian's).

cyclik_install_dependencies() {
  local missing=()
  command -v npm > /dev/null 2>&1 || missing+=(nodejs npm)
  for package in "${CYCLIK_PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$package")
    fi
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "cyclik: installing ${missing[*]}"
    local sudo=""
    [ "$(id -u)" -ne 0 ] && sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends \
      "${missing[@]}"
  fi
  cyclik_install_viewer
}

# three.js for the viewer page (viewer/node_modules), installed from the lock file when missing
# or older than the lock file; the CMake build only reads it.
cyclik_install_viewer() {
  local viewer=$CYCLIK_ROOT/viewer
  local installed=$viewer/node_modules/.package-lock.json
  if [ ! -f "$installed" ] || [ "$viewer/package-lock.json" -nt "$installed" ]; then
    echo "cyclik: npm ci in viewer/ (three.js for the viewer page)"
    npm ci --prefix "$viewer" --no-audit --no-fund --loglevel=error
  fi
}

# cyclik_build [TARGET...]: configure once (extra options in $CYCLIK_CMAKE_ARGS), then build.
cyclik_build() {
  if [ ! -f "$CYCLIK_BUILD_DIR/CMakeCache.txt" ]; then
    # shellcheck disable=SC2086
    cmake -S "$CYCLIK_ROOT" -B "$CYCLIK_BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      ${CYCLIK_CMAKE_ARGS:-}
  fi
  if [ $# -gt 0 ]; then
    cmake --build "$CYCLIK_BUILD_DIR" -j "$(nproc)" --target "$@"
  else
    cmake --build "$CYCLIK_BUILD_DIR" -j "$(nproc)"
  fi
}
