# Shared set-up for scripts/run and scripts/test (sourced, not executed): install the Debian
# packages that are missing, then configure and build into $BB_BUILD_DIR. Idempotent and fast on a
# second call: apt-get runs only when a package is missing, CMake only rebuilds what changed.
set -euo pipefail

BB_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# SDPA solves through OpenBLAS, whose thread pool oversubscribes the cores when ctest runs tests in
# parallel (36 sm-sdp steps: 28 s wall against 0.78 s single-threaded on a loaded 2-core machine).
export OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1}
BB_BUILD_DIR=${BB_BUILD_DIR:-$BB_ROOT/build}
BB_BUILD_TYPE=${BB_BUILD_TYPE:-Release}
BB_CMAKE_ARGS=${BB_CMAKE_ARGS:-}
# The instruction set (cmake/BbArch.cmake): native, x86-64-v3, x86-64-v2 or portable. Unset, a new
# build folder gets native and an existing one keeps what it was configured with.
BB_ARCH=${BB_ARCH:-}

BB_PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libboost-dev libfmt-dev libyaml-cpp-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev libnlopt-dev libnlopt-cxx-dev libsdpa-dev
  libsqlite3-dev
  # Outcomes travel between MPI ranks as Boost.Serialization archives; `mpirun -np K beliefbench
  # run` and its two-rank test need Open MPI.
  libboost-serialization-dev libopenmpi-dev openmpi-bin
  # the sparse track: CHOLMOD (kf-sparse's sparse Cholesky factorisations)
  libsuitesparse-dev
  # `beliefbench report` inlines Chart.js into its page; its browser test opens the page in
  # headless Chromium.
  libjs-chart.js chromium
  # The Python module (docs/python.md) and its pytest suite.
  pybind11-dev python3-dev python3-numpy python3-pytest
)

# scripts/test --fuzz: clang and its runtime libraries, libFuzzer's among them (Debian 12 installs
# them apart from the compiler, and only as a recommendation).
BB_FUZZ_PACKAGES=(clang libclang-rt-dev)

# bb_install_packages [PACKAGE ...]: installs those of the packages (default: BB_PACKAGES) that
# are missing.
bb_install_packages() {
  local wanted=("$@")
  if ((${#wanted[@]} == 0)); then wanted=("${BB_PACKAGES[@]}"); fi
  local missing=()
  local pkg
  for pkg in "${wanted[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q 'install ok installed'; then
      missing+=("$pkg")
    fi
  done
  if ((${#missing[@]} == 0)); then return 0; fi
  echo "beliefbench: installing missing Debian packages: ${missing[*]}"
  local sudo=()
  if [[ $(id -u) -ne 0 ]]; then sudo=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get update -qq
  "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

bb_build() {
  local jobs launcher=() arch=() python=()
  jobs=$(nproc 2>/dev/null || echo 2)
  # ccache, where installed, only shortens rebuilds; paths relative to the checkout let two
  # clones share its entries.
  if command -v ccache >/dev/null; then
    export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$BB_ROOT}
    launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  fi
  if [[ -n $BB_ARCH ]]; then arch=(-DBB_ARCH="$BB_ARCH"); fi
  # The Python module is built for Debian's interpreter, whose numpy and pytest the packages above
  # install; a python3 earlier on PATH (a virtualenv, pyenv) may lack them. Set Python3_EXECUTABLE
  # in BB_CMAKE_ARGS to build for another one.
  if [[ -x /usr/bin/python3 && $BB_CMAKE_ARGS != *Python3_EXECUTABLE* ]]; then
    python=(-DPython3_EXECUTABLE=/usr/bin/python3)
  fi
  # shellcheck disable=SC2086
  cmake -S "$BB_ROOT" -B "$BB_BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE="$BB_BUILD_TYPE" "${launcher[@]}" "${arch[@]}" "${python[@]}" $BB_CMAKE_ARGS \
    > "$BB_BUILD_DIR.configure.log" 2>&1 || { cat "$BB_BUILD_DIR.configure.log"; return 1; }
  cmake --build "$BB_BUILD_DIR" -j "$jobs"
}
