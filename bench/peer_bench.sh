#!/usr/bin/env bash
# caldem against LAMMPS on the peer calendering case of ../shared/peers, in
# turns, on the same packing files, and the ratio of the medians.
#
#   bash bench/peer_bench.sh                 # N = 10^4 and 10^5, 1 and 2 cores, 3 repetitions
#   NS="10000" REPS=5 bash bench/peer_bench.sh
#   CEILING=1 bash bench/peer_bench.sh       # and each code's two-core ceiling
#
# Each repetition runs, one after the other: caldem on 1 and 2 threads
# (`caldem bench`), LAMMPS gran/hertz/history (its fastest granular kernel)
# on 1 rank and on 2 ranks (`mpirun -np 2`: Debian's LAMMPS has no OpenMP),
# so slow phases of a noisy machine hit both codes alike. The dense stage's
# particle-steps per second are compared (../shared/peers/RESULTS.md).
# With CEILING=1 each repetition also runs each code twice at once, one
# single-threaded process pinned to each core, and reports the sum ("2x1"):
# what two cores give that code when nothing is shared but the machine (its
# caches, memory and whatever else the host runs), the ceiling of its
# 2-thread or 2-rank speed on that machine.
# With BEDS=1 each repetition also runs caldem's EEPA bed (`--law eepa`) and
# bonded bed (`--bonds 6`) of the same packing on 1 and 2 threads, reported
# against LAMMPS's Hertz bed (LAMMPS has neither law: those ratios only say
# what the heavier physics costs).
# With MPI=1 each repetition also runs caldem decomposed over 2 MPI ranks of
# one thread (`mpirun -np 2 caldem bench`, docs/parallel.md), reported as
# cores "2r" against LAMMPS's 2 ranks, with its communication per step.
# Installs lammps and openmpi-bin (Debian, --no-install-recommends) if missing.
# Raw logs in ${OUT:-bench/results}/.
set -euo pipefail
cd "$(dirname "$0")/.."
peers="${CALDEM_PEERS:-../shared/peers}"
NS=${NS:-"10000 100000"}
REPS=${REPS:-3}
CEILING=${CEILING:-0}
BEDS=${BEDS:-0}
MPI=${MPI:-0}
OUT=${OUT:-bench/results}
CALDEM=${CALDEM:-build/app/caldem}

need=()
command -v lmp > /dev/null 2>&1 || need+=(lammps)
command -v mpirun > /dev/null 2>&1 || need+=(openmpi-bin)
if [ ${#need[@]} -gt 0 ]; then
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need[@]}"
fi
[ -x "$CALDEM" ] || { echo "peer_bench: $CALDEM is missing; run scripts/build.sh first" >&2; exit 1; }
NS="$NS" bash bench/make_packings.sh > /dev/null
mkdir -p "$OUT"
data_dir=$(cd bench/data && pwd)
out_dir=$(cd "$OUT" && pwd)
peers_dir=$(cd "$peers" && pwd)

# The calibrated gran/hertz/history constants of the peers (calib_hertzhist.py, RESULTS.md).
KN=7.326007e+08 KT=9.049774e+08 GN=3.802013e+13 GT=1.901006e+13

run_lammps() {  # n ranks rep [cpu: one rank pinned there, log tagged with it]
  local n=$1 np=$2 rep=$3 cpu=${4:-} log
  log="$out_dir/lmp_hertzhist_n${n}_np${np}_r${rep}${cpu:+_cpu$cpu}.log"
  local -a pre=()
  [ "$np" = 2 ] && pre=(mpirun --allow-run-as-root --bind-to core -np 2)
  [ -n "$cpu" ] && pre=(taskset -c "$cpu")
  (cd "$data_dir" && OMP_NUM_THREADS=1 "${pre[@]}" lmp -in "$peers_dir/in.calender.lmp" \
     -var data "data.n$n" -var model hertzhist -var s2 $((120000000 / n)) \
     -var kn $KN -var kt $KT -var gn $GN -var gt $GT -log "$log" -screen none)
  # The second 'Loop time' line is the dense stage.
  awk -v n="$n" '/^Loop time/ {k++; if (k == 2) printf "%.4g\n", n * $9 / $4}' "$log"
}

run_caldem() {  # n threads rep [cpu: pinned there, log tagged with it] [bed: eepa|bonded]
  local n=$1 t=$2 rep=$3 cpu=${4:-} bed=${5:-} log
  log="$out_dir/caldem_n${n}_t${t}_r${rep}${cpu:+_cpu$cpu}${bed:+_$bed}.log"
  local -a pre=() extra=()
  [ -n "$cpu" ] && pre=(taskset -c "$cpu")
  [ "$bed" = eepa ] && extra=(--law eepa)
  [ "$bed" = bonded ] && extra=(--bonds 6)
  "${pre[@]}" "$CALDEM" bench --n "$n" --threads "$t" --data "$data_dir" "${extra[@]}" > "$log" 2>&1
  awk -v n="$n" '$1 == n {print $11}' "$log"
}

# caldem decomposed over 2 ranks of one thread (its log has the MPI traffic per step).
run_caldem_mpi() {  # n rep
  local n=$1 rep=$2 log
  log="$out_dir/caldem_n${n}_np2_r${rep}.log"
  mpirun --allow-run-as-root --bind-to core -np 2 "$CALDEM" bench --n "$n" --threads 1 --data "$data_dir" > "$log" 2>&1
  awk -v n="$n" '$1 == n {print $11}' "$log"
}

# Two single-threaded runs at once, one on each core: the sum of their speeds.
run_pair() {  # run_caldem|run_lammps n rep
  local run=$1 n=$2 rep=$3 a b
  a=$(mktemp) b=$(mktemp)
  "$run" "$n" 1 "$rep" 0 > "$a" & local pid=$!
  "$run" "$n" 1 "$rep" 1 > "$b"
  wait "$pid"
  # Both runs must have reported, or the sum is no ceiling.
  awk '$1 + 0 > 0 {s += $1; k++} END {if (k == 2) printf "%.4g\n", s; else print "nan"}' "$a" "$b"
  rm -f "$a" "$b"
}

median() { sort -g | awk '{a[NR] = $1} END {if (NR % 2) print a[(NR + 1) / 2]; else print (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }

echo "peer benchmark, dense stage, particle-steps/s; $(date -u +%F) on $(lscpu | sed -n 's/^Model name: *//p') ($(nproc) cores)"
for n in $NS; do
  declare -A got=()
  for rep in $(seq 1 "$REPS"); do
    for c in 1 2; do
      rc=$(run_caldem "$n" "$c" "$rep"); got[caldem_$c]+="$rc "
      rl=$(run_lammps "$n" "$c" "$rep"); got[lammps_$c]+="$rl "
      echo "  N = $n rep $rep cores $c: caldem $rc  lammps $rl"
      if [ "$BEDS" = 1 ]; then
        re=$(run_caldem "$n" "$c" "$rep" "" eepa); got[eepa_$c]+="$re "
        rb=$(run_caldem "$n" "$c" "$rep" "" bonded); got[bonded_$c]+="$rb "
        echo "  N = $n rep $rep cores $c: caldem EEPA $re  bonded $rb"
      fi
    done
    if [ "$MPI" = 1 ]; then
      rc=$(run_caldem_mpi "$n" "$rep"); got[caldem_2r]+="$rc "
      got[lammps_2r]+="$(echo "${got[lammps_2]}" | awk '{print $NF}') "  # this repetition's 2 ranks
      echo "  N = $n rep $rep 2 ranks: caldem $rc  lammps (above) $(echo "${got[lammps_2]}" | awk '{print $NF}')"
      sed -n 's/^  stage 2 per step: /  N = '"$n"' rep '"$rep"' 2 ranks, dense stage per step: /p' \
        "$out_dir/caldem_n${n}_np2_r${rep}.log"
    fi
    if [ "$CEILING" = 1 ]; then
      rc=$(run_pair run_caldem "$n" "$rep"); got[caldem_2x1]+="$rc "
      rl=$(run_pair run_lammps "$n" "$rep"); got[lammps_2x1]+="$rl "
      echo "  N = $n rep $rep cores 2x1: caldem $rc  lammps $rl"
    fi
  done
  cases="1 2"
  [ "$MPI" = 1 ] && cases="$cases 2r"
  [ "$CEILING" = 1 ] && cases="$cases 2x1"
  for c in $cases; do
    mc=$(echo "${got[caldem_$c]}" | tr ' ' '\n' | grep . | median)
    ml=$(echo "${got[lammps_$c]}" | tr ' ' '\n' | grep . | median)
    printf "N = %-7s cores = %-3s  caldem median %.3g (%s)  lammps median %.3g (%s)  ratio %.2f\n" "$n" "$c" "$mc" \
      "$(echo ${got[caldem_$c]})" "$ml" "$(echo ${got[lammps_$c]})" "$(awk -v a="$mc" -v b="$ml" 'BEGIN {print a / b}')"
    if [ "$BEDS" = 1 ] && [ "$c" != 2x1 ] && [ "$c" != 2r ]; then
      for bed in eepa bonded; do
        mb=$(echo "${got[${bed}_$c]}" | tr ' ' '\n' | grep . | median)
        printf "N = %-7s cores = %-3s  caldem %-6s median %.3g (%s)  against lammps Hertz %.2f, caldem Hertz %.2f\n" \
          "$n" "$c" "$bed" "$mb" "$(echo ${got[${bed}_$c]})" "$(awk -v a="$mb" -v b="$ml" 'BEGIN {print a / b}')" \
          "$(awk -v a="$mb" -v b="$mc" 'BEGIN {print a / b}')"
      done
    fi
  done
  unset got
done
