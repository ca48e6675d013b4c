#!/usr/bin/env bash
# Writes the peer benchmark's packing files into bench/data/ with the peers'
# own generator (../shared/peers/gen_packing.py; Debian's numpy and scipy),
# so caldem and LAMMPS run on byte-identical inputs (sha256 in the .info files).
set -euo pipefail
cd "$(dirname "$0")/.."
peers="${CALDEM_PEERS:-../shared/peers}"
need=()
for p in python3-numpy python3-scipy; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if [ ${#need[@]} -gt 0 ]; then
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need[@]}"
fi
mkdir -p bench/data
for n in ${NS:-10000 100000}; do
  [ -f "bench/data/data.n$n" ] || /usr/bin/python3 "$peers/gen_packing.py" --n "$n" --out "bench/data/data.n$n"
done
ls -l bench/data
