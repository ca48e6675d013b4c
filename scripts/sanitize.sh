#!/usr/bin/env bash
# The sanitizer pass of scripts/test.sh: core_tests and caldem with ASan and
# UBSan (-O1, every UBSan finding fatal) in build-sanitize/, then the fast core
# tests and the fuzz corpus (tests/fuzz/fuzz_scenarios.py) on them.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
start=$(date +%s)
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCALDEM_SANITIZE=ON \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  > build-sanitize-configure.log 2>&1 || { cat build-sanitize-configure.log; exit 1; }
cmake --build build-sanitize -j "$jobs" --target core_tests caldem
built=$(date +%s)
# Leaks are not looked for: VTK and OSMesa keep caches until exit.
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:allocator_may_return_null=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export OMP_WAIT_POLICY=PASSIVE
# The tests of long runs and large beds (the Release pass runs them; each
# takes 5-45 s there) stay out of this pass; the rest run under the sanitizers.
slow='Determinism.*:EnergyConservation.*:Eepa.BedWithoutPow*:Eepa.FormWithoutPow*:Eepa.PlasticBounce*'
slow+=':BondedPair.UndampedBondConservesEnergy:HeatConduction.TwoParticlesEquilibrate*:HeatConduction.Chain*'
slow+=':*Parallel*:ElectrodeGeneration.*:Tortuosity.*:NeighborList.SmallSpheresBesideLargeOnes*'
build-sanitize/tests/core_tests --gtest_filter="-$slow" --gtest_brief=1
tested=$(date +%s)
python3 tests/fuzz/fuzz_scenarios.py --caldem build-sanitize/app/caldem --scenarios resources/scenarios \
  --work build-sanitize/fuzz --seed 39 --count 300 --jobs "$jobs" --memory-mb 0 --time-factor 4
echo "sanitize: build $((built - start)) s, core tests $((tested - built)) s, fuzz corpus $(($(date +%s) - tested)) s"
