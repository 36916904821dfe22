#!/usr/bin/env bash
# Configures and builds vfe in ${VFE_BUILD_DIR:-build} (Release). Extra arguments go to cmake's configure step.
# Uses ccache when it is installed (scripts/setup.sh installs it): rebuilds of an unchanged file, in this clone or
# another clone on the same machine, are then cache hits.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${VFE_BUILD_DIR:-build}
launcher=()
if command -v ccache >/dev/null 2>&1; then
  export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
  launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=${VFE_BUILD_TYPE:-Release} "${launcher[@]}" "$@" >/dev/null
cmake --build "$build_dir" -j "$(nproc)"
