#!/usr/bin/env bash
# The cost of a picture, stage by stage (docs/rendering.md): offscreen through
# OSMesa (tests/scenes/render_benchmark.cpp) and in the GUI's view under Xvfb
# (tests/widgets/view_benchmark.cpp), for each particle count, particle style
# and layer set. With BASE set to another build directory (the code before a
# change), each case runs in turns A B B A ... between BASE and this build, so
# both see the same load; the summary gives each one's median and spread.
#
#   bench/render_bench.sh [headless|gui|all]
#
# Environment (defaults in brackets):
#   NS ["10000 50000 100000"]   STYLES ["splats spheres"]
#   LAYERS ["particles particles,force_chains"]   (comma lists of particles, force_chains, bonds)
#   REPS [2] turns per build   FRAMES [3] pictures per turn after the first
#   SIZE [1600x1000] headless picture, VIEW [770x870] the GUI's 3-D view
#   BASE [unset] another build dir   CALDEM_BUILD [build] this one
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
what=${1:-all}
ns=${NS:-10000 50000 100000}
styles=${STYLES:-splats spheres}
layer_sets=${LAYERS:-particles particles,force_chains}
reps=${REPS:-2}
frames=${FRAMES:-3}
size=${SIZE:-1600x1000}
view=${VIEW:-770x870}
new=${CALDEM_BUILD:-$root/build}
log=$(mktemp -d)/render_bench
mkdir -p "$log"
builds=("$new")
[ -n "${BASE:-}" ] && builds=("$BASE" "$new")
for b in "${builds[@]}"; do
  cmake --build "$b" --target scenes_render_benchmark view_benchmark > /dev/null 2>&1 ||
    [ -x "$b/tests/scenes_render_benchmark" ] || { echo "cannot build the benchmarks in $b" >&2; exit 1; }
done

# One turn of one case with one build; prints its output and keeps it.
turn() {  # build kind n style layers rep
  local b=$1 kind=$2 n=$3 style=$4 layers=$5 rep=$6 tag
  tag=$( [ "$b" = "$new" ] && echo new || echo base )
  local out="$log/$kind.$n.$style.$layers.$tag.$rep"
  if [ "$kind" = headless ]; then
    nice "$b/tests/scenes_render_benchmark" "$n" "$style" "$layers" "$size" "$frames" > "$out" 2>/dev/null
  else
    nice "$root/tests/widgets/xvfb_run.sh" "$b/tests/view_benchmark" "$n" "$style" "$layers" "$view" "$((frames * 3))" \
      2>/dev/null | grep -v -e WARN -e QStandardPaths > "$out"
  fi
  echo "== $tag turn $rep: $kind $n $style $layers (load $(cut -d' ' -f1 /proc/loadavg))"
  cat "$out"
}

kinds=()
[ "$what" = headless ] || [ "$what" = all ] && kinds+=(headless)
[ "$what" = gui ] || [ "$what" = all ] && kinds+=(gui)
for kind in "${kinds[@]}"; do
  for n in $ns; do
    for style in $styles; do
      for layers in $layer_sets; do
        for ((r = 0; r < reps; ++r)); do
          if [ ${#builds[@]} -eq 1 ]; then turn "$new" "$kind" "$n" "$style" "$layers" "$r"
          elif ((r % 2 == 0)); then
            turn "$BASE" "$kind" "$n" "$style" "$layers" "$r"; turn "$new" "$kind" "$n" "$style" "$layers" "$r"
          else
            turn "$new" "$kind" "$n" "$style" "$layers" "$r"; turn "$BASE" "$kind" "$n" "$style" "$layers" "$r"
          fi
        done
      done
    done
  done
done

# Summary: per case and build, the median over turns of the picture's time
# (headless: render_png; GUI: a frame of a new snapshot while running), with
# the spread of the turns.
python3 - "$log" <<'EOF'
import glob, os, re, statistics, sys
rows = {}
for path in sorted(glob.glob(sys.argv[1] + "/*")):
    kind, n, style, layers, tag, rep = os.path.basename(path).split(".")
    text = open(path).read()
    if kind == "headless":
        m = re.search(r"picture \(render_png\)\s+([\d.]+)\s+\(\s*([\d.]+) \.\.\s*([\d.]+)\)\s+([\d.]+)", text)
    else:
        m = re.search(r"running, new snapshot:\s+frame\s+([\d.]+) ms \(\s*([\d.]+) \.\.\s*([\d.]+)\).*?GUI thread\s+([\d.]+)", text)
    if m:
        rows.setdefault((kind, int(n), style, layers, tag), []).append((float(m.group(1)), float(m.group(4))))
print("\n%-8s %7s %-8s %-24s %-5s %s" % ("kind", "N", "style", "layers", "build", "wall ms median (turns) / cpu ms median"))
for key in sorted(rows):
    walls = [w for w, _ in rows[key]]
    cpus = [c for _, c in rows[key]]
    print("%-8s %7d %-8s %-24s %-5s %8.1f (%s) / %.1f" % (*key, statistics.median(walls),
          ", ".join("%.0f" % w for w in walls), statistics.median(cpus)))
EOF
echo "(each turn's output: $log)"
