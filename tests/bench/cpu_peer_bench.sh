#!/usr/bin/env bash
# The CPU backend against VTK's CPU ray caster, in one run: the head CT sample (Debian's
# invesalius-examples), 800x600, VTK's front framing (ResetCamera, camera on +y, view-up +z),
# the ct-bone transfer function and svr's lighting on both sides, 2 threads each.
# VTK: vtkFixedPointVolumeRayCastMapper, trilinear, shaded, 1 mm samples (tests/bench/vtk_peer.py,
# under Xvfb). svr: render_bench's trace time in the same camera. The two alternate for
# --rounds rounds; prints the medians and the median of the rounds' ratios, VTK's time / svr's.
#   tests/bench/cpu_peer_bench.sh [--bin DIR] [--frames N] [--threads T] [--rounds R]
# Installs python3-vtk9, NumPy and Xvfb when missing (scripts/install-deps.sh peer).
set -euo pipefail

root=$(cd "$(dirname "$0")/../.." && pwd)
bin=$root/build/bin frames=10 threads=2 rounds=3
while [ $# -gt 0 ]; do
    case $1 in
        --bin) bin=$2; shift 2 ;;
        --frames) frames=$2; shift 2 ;;
        --threads) threads=$2; shift 2 ;;
        --rounds) rounds=$2; shift 2 ;;
        *) sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'; exit 2 ;;
    esac
done
for tool in render_bench svr-preprocess; do
    [ -x "$bin/$tool" ] || { echo "cpu_peer_bench: $bin/$tool is missing: build first (scripts/build.sh)" >&2; exit 1; }
done

bash "$root/scripts/install-deps.sh" peer
"$root/scripts/fetch-samples.sh" "$root/data/samples" > /dev/null
dataset=$root/data/datasets/cranium
[ -f "$dataset/bricks.db" ] || "$bin/svr-preprocess" build "$root/data/samples/cranium.nhdr" -o "$dataset" --overwrite
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

vtk() {
    xvfb-run -a /usr/bin/python3 "$root/tests/bench/vtk_peer.py" "$root/data/samples/cranium.nhdr" \
        --tf "$root/common/render/presets/ct-bone.json" --view-out "$work/view.json" \
        --frames "$frames" --threads "$threads" | sed -n 's/^vtk_frames_ms //p'
}
# The host's speed drifts from minute to minute (shared cores), so VTK and svr alternate, round
# by round, and each round gives its own ratio; the table shows the medians over the rounds.
for round in $(seq "$rounds"); do
    echo "vtk $round $(vtk)" >> "$work/vtk.txt"
    "$bin/render_bench" "$dataset" --view "$work/view.json" --cases linear:1,split:1,split:8,nearest:8 \
        --repeats "$frames" --threads "$threads" | awk -v r="$round" '!/^#/ && $1 != "method" {print r, $1, $2, $4}' >> "$work/svr.txt"
done
median() { sort -g | awk '{v[NR]=$1} END {print (NR % 2) ? v[(NR+1)/2] : (v[NR/2] + v[NR/2+1]) / 2}'; }
for round in $(seq "$rounds"); do
    grep "^vtk $round " "$work/vtk.txt" | cut -d' ' -f3- | tr ' ' '\n' | median | sed "s/^/$round /"
done > "$work/vtk-median.txt"

echo "# head CT (invesalius-examples cranium, 256x256x108 int16), 800x600, $threads threads, $(nproc) cores: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
echo "# VTK $(/usr/bin/python3 -c 'import vtk; print(vtk.vtkVersion.GetVTKVersion())') vtkFixedPointVolumeRayCastMapper, median of $frames frames per round: $(cut -d' ' -f2 "$work/vtk-median.txt" | tr '\n' ' ')ms"
echo "# svr: render_bench trace ms, median of $frames repeats per round; $rounds rounds, medians over them"
printf "%-8s %5s %10s %10s %9s\n" method tau svr_ms vtk_ms vtk/svr
for item in linear:1 split:1 split:8 nearest:8; do
    m=${item%:*} tau=${item#*:}
    svr=$(awk -v m="$m" -v t="$tau" '$2 == m && $3 == t {print $4}' "$work/svr.txt" | median)
    vtk_ms=$(cut -d' ' -f2 "$work/vtk-median.txt" | median)
    ratio=$(join <(sort "$work/vtk-median.txt") <(awk -v m="$m" -v t="$tau" '$2 == m && $3 == t {print $1, $4}' "$work/svr.txt" | sort) |
        awk '{print $2 / $3}' | median)
    printf "%-8s %5s %10.1f %10.1f %8.2fx\n" "$m" "$tau" "$svr" "$vtk_ms" "$ratio"
done
