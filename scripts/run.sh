#!/usr/bin/env bash
# Sets up, builds and runs vfe's main job.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
./build/bin/vfe estimate data/kitti_raw_oxts/2011_09_30_drive_0018.csv --robust
