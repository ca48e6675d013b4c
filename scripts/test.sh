#!/usr/bin/env bash
# Set-up and the whole test suite through ctest. CALDEM_SKIP_SLOW=1 skips the
# tests labelled slow (end-to-end runs) for quick local iterations.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
args=(--test-dir build --output-on-failure -j "$(nproc 2>/dev/null || echo 2)")
if [ "${CALDEM_SKIP_SLOW:-0}" = "1" ]; then args+=(-LE slow); fi
ctest "${args[@]}"
