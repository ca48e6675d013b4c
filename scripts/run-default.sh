#!/usr/bin/env bash
# Set-up and the main job: builds caldem and runs the built-in default scenario
# headless, writing its outputs to out/default (or the folder given).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
out="${1:-out/default}"
build/app/caldem run --out "$out"
