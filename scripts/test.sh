#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite (C++ through ctest, Python through pytest).
set -euo pipefail
cd "$(dirname "$0")/.."
VFE_WITH_BROWSER=1 bash scripts/setup.sh
bash scripts/build.sh "$@"
build_dir=${VFE_BUILD_DIR:-build}
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)"
