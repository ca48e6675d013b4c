#!/usr/bin/env bash
# Rewrites the stored final states of the regression cases from the current
# build (only after an intended change of the results).
set -euo pipefail
cd "$(dirname "$0")/../.."
for case in regression_hertz; do
  build/app/caldem run "tests/data/$case.yaml" --out "/tmp/caldem_$case" --threads 1 > /dev/null
  cp "/tmp/caldem_$case/particles_final.csv" "tests/data/${case}_final.csv"
done
