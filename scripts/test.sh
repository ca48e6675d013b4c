#!/usr/bin/env bash
# Set-up and the whole test suite through ctest. CALDEM_SKIP_SLOW=1 skips the
# tests labelled slow (end-to-end runs) for quick local iterations.
# Then the sanitizer pass (CALDEM_SKIP_SANITIZE=1 skips it): the core tests and
# the caldem program built with ASan and UBSan (CALDEM_SANITIZE=ON) in
# build-sanitize/, only the targets the tests need, and the fast core tests
# plus the fuzz corpus run on them.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
jobs=$(nproc 2>/dev/null || echo 2)
args=(--test-dir build --output-on-failure -j "$jobs")
if [ "${CALDEM_SKIP_SLOW:-0}" = "1" ]; then args+=(-LE slow); fi
ctest "${args[@]}"

if [ "${CALDEM_SKIP_SANITIZE:-0}" != "1" ]; then
  bash scripts/sanitize.sh
fi
