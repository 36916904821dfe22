#!/usr/bin/env bash
# Sets up, builds and runs vfe's main job: the default Monte Carlo experiment, then its accuracy report.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
mkdir -p out
./build/bin/vfe sweep experiments/configs/default.toml -o out/default.h5 --force "$@"
./build/bin/vfe report out/default.h5 -o out/default_report
