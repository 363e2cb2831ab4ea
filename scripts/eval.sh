#!/usr/bin/env bash
# Speed against accuracy (SPEC §9, docs/EVALUATION.md): runs svr-bench over every dataset of the
# evaluation on the backend given, writes CSV, side-by-side pictures and (when gnuplot is
# installed) the PNG charts into one output folder. Unattended: no network, no prompts.
#
#   scripts/eval.sh [--backend cpu|cuda] [--out DIR] [--work DIR] [--bin DIR] [--samples DIR]
#                   [--size WxH] [--repeats N] [--datasets a,b,...] [--scaling 256,512,1024]
#                   [--phantom-size 256] [--pack]   --pack: also DIR.tar.gz of everything
#                   (--datasets none / --scaling none skip a part)
#   scripts/eval.sh --charts-only DIR          charts from CSV already in DIR (gnuplot needed)
#
# Datasets: cranium-bone, cranium-spike (sample head CT, ct-bone and ct-spike presets), mri
# (Colin27 T1), mri-float32 (the same as float32), aal (AAL atlas, 116 labels), atlas-int16 (the
# same as signed 16-bit labels), labels-phantom (256^3), sheets (256^3 one-voxel
# sheets and tubes), plus the working set against view distance (cranium-bone, labels-phantom)
# and against dataset size (CT phantoms, --scaling). Samples come from data/samples (made by
# scripts/fetch-samples.sh); datasets are built into --work once and reused.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"

backend=cpu
out="$root/docs/eval"
work="${TMPDIR:-/tmp}/svr-eval-work"
bin="$root/build/bin"
samples="$root/data/samples"
size=800x600
repeats=5
datasets="cranium-bone,cranium-spike,mri,mri-float32,aal,atlas-int16,labels-phantom,sheets"
scaling="256,512,1024"
phantom=256
pack=0
charts_only=""
while [[ $# -gt 0 ]]; do
    case "$1" in
        --backend) backend="$2"; shift 2 ;;
        --out) out="$2"; shift 2 ;;
        --work) work="$2"; shift 2 ;;
        --bin) bin="$2"; shift 2 ;;
        --samples) samples="$2"; shift 2 ;;
        --size) size="$2"; shift 2 ;;
        --repeats) repeats="$2"; shift 2 ;;
        --datasets) datasets="$2"; shift 2 ;;
        --scaling) scaling="$2"; shift 2 ;;
        --phantom-size) phantom="$2"; shift 2 ;;
        --pack) pack=1; shift ;;
        --charts-only) charts_only="$2"; shift 2 ;;
        -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
        *) echo "eval.sh: unknown option $1 (try --help)" >&2; exit 2 ;;
    esac
done

# ---------------------------------------------------------------------------------------------
# Charts (gnuplot): per dataset, error against frame time, one curve per method, points
# labelled by tau; the working set against tau, view distance and dataset size.
charts() {
    local dir="$1"
    if ! command -v gnuplot >/dev/null; then
        echo "eval.sh: gnuplot not found, CSV only (apt-get install gnuplot-nox for charts)" >&2
        return 0
    fi
    local tmp
    tmp="$(mktemp -d)"
    for summary in "$dir"/*-summary.csv; do
        [[ -e "$summary" ]] || continue
        local name
        name="$(basename "$summary" -summary.csv)"
        for m in split nearest linear; do
            # time_ms tau psnr ssim ciede2000 silhouette false_colour bricks cut_MB
            awk -F, -v m="$m" 'NR > 1 && $3 == m { print $10, $4 + 0, $14, $15, $16, $17, $18, $11, $12 / 1e6 }' \
                "$summary" > "$tmp/$name-$m.dat"
        done
        local backendName timeLabel
        backendName="$(awk -F, 'NR == 2 { print $6 }' "$summary")"
        timeLabel="frame time, ms (wall, CPU)"
        [[ "$backendName" == cuda ]] && timeLabel="kernel time, ms (CUDA events)"
        gnuplot <<EOF || echo "eval.sh: a gnuplot chart failed" >&2
set terminal pngcairo size 1500,900 font "sans,10"
set output "$dir/$name-error-vs-time.png"
set multiplot layout 2,3 title "$name: error against time, median over views ($backendName); labels are tau"
set grid
set key top right
set xlabel "$timeLabel"
set logscale x
S = "$tmp/$name-split.dat"; N = "$tmp/$name-nearest.dat"; L = "$tmp/$name-linear.dat"
do for [col in "3 4 5 6 7"] {
    c = col + 0
    t = c == 3 ? "PSNR, dB (higher is better)" : c == 4 ? "SSIM (higher is better)" : c == 5 ? "mean CIEDE2000 (lower is better)" : c == 6 ? "silhouette error (lower is better)" : "false-colour fraction (lower is better)"
    set title t
    set ylabel ""
    plot S using 1:c with linespoints lc rgb "#d62728" pt 7 title "split", \
         N using 1:c with linespoints lc rgb "#1f77b4" pt 5 title "nearest", \
         L using 1:c with linespoints lc rgb "#2ca02c" pt 9 title "linear", \
         for [f in S." ".N." ".L] f using 1:c:(sprintf("%g", column(2))) with labels offset 0.8,0.6 font ",8" notitle
}
unset logscale x
set logscale x 2
set logscale y
set xlabel "tau, pixels"
set title "working set: bricks the cut needs"
plot S using 2:8 with linespoints lc rgb "#d62728" pt 7 title "split", \
     N using 2:8 with linespoints lc rgb "#1f77b4" pt 5 title "nearest", \
     L using 2:8 with linespoints lc rgb "#2ca02c" pt 9 title "linear"
unset multiplot
EOF
    done

    # Working set against tau, all datasets, split (bricks and MB of payload).
    local specs=()
    for summary in "$dir"/*-summary.csv; do
        [[ -e "$summary" ]] || continue
        local name
        name="$(basename "$summary" -summary.csv)"
        awk -F, 'NR > 1 && $3 == "split" { print $4 + 0, $11, $12 / 1e6, $13 }' "$summary" > "$tmp/ws-$name.dat"
        specs+=("$name")
    done
    if [[ ${#specs[@]} -gt 0 ]]; then
        gnuplot <<EOF || echo "eval.sh: a gnuplot chart failed" >&2
set terminal pngcairo size 1200,500 font "sans,10"
set output "$dir/workingset-tau.png"
set multiplot layout 1,2 title "Working set against tau (split, median over the 10 views)"
set grid
set logscale xy
set xlabel "tau, pixels"
set key top right
set title "bricks the cut needs"
plot for [n in "${specs[*]}"] sprintf("$tmp/ws-%s.dat", n) using 1:2 with linespoints title n
set title "payload MB the cut needs (decoded)"
plot for [n in "${specs[*]}"] sprintf("$tmp/ws-%s.dat", n) using 1:3 with linespoints title n
unset multiplot
EOF
    fi

    # Working set against view distance.
    local dspecs=()
    for csv in "$dir"/*-distance.csv; do
        [[ -e "$csv" ]] || continue
        local name
        name="$(basename "$csv" -distance.csv)"
        for m in split nearest linear; do
            for t in 1 8; do
                awk -F, -v m="$m" -v t="$t" 'NR > 1 && $2 == m && $3 + 0 == t { print $4, $7, $8 / 1e6, $6 }' "$csv" \
                    > "$tmp/dist-$name-$m-$t.dat"
            done
        done
        dspecs+=("$name")
    done
    if [[ ${#dspecs[@]} -gt 0 ]]; then
        gnuplot <<EOF || echo "eval.sh: a gnuplot chart failed" >&2
set terminal pngcairo size 1200,500 font "sans,10"
set output "$dir/workingset-distance.png"
set multiplot layout 1,${#dspecs[@]} title "Working set against view distance (1 = the volume fills the view)"
set grid
set logscale xy
set xlabel "distance / framing distance"
set ylabel "bricks"
do for [n in "${dspecs[*]}"] {
    set title n
    plot for [m in "split nearest linear"] for [t in "1 8"] sprintf("$tmp/dist-%s-%s-%s.dat", n, m, t) using 1:2 with linespoints title sprintf("%s tau %s", m, t)
}
unset multiplot
EOF
    fi

    # Working set against dataset size.
    if [[ -e "$dir/scaling.csv" ]]; then
        for m in split nearest linear; do
            for t in 1 8; do
                awk -F, -v m="$m" -v t="$t" 'NR > 1 && $3 == m && $4 + 0 == t { print $2, $7, $8 / 1e6, $9, $6 }' \
                    "$dir/scaling.csv" > "$tmp/size-$m-$t.dat"
            done
        done
        gnuplot <<EOF || echo "eval.sh: a gnuplot chart failed" >&2
set terminal pngcairo size 1200,500 font "sans,10"
set output "$dir/workingset-size.png"
set multiplot layout 1,2 title "Working set against dataset size (CT phantom N^3, view near-az30)"
set grid
set logscale xy
set xlabel "voxels"
set key top left
set title "bricks: the cut against the whole dataset"
plot for [m in "split nearest linear"] for [t in "1 8"] sprintf("$tmp/size-%s-%s.dat", m, t) using 1:2 with linespoints title sprintf("%s tau %s", m, t), \
     "$tmp/size-split-1.dat" using 1:4 with lines dt 2 lc rgb "black" title "all bricks of the dataset"
set title "frame time, ms"
plot for [m in "split nearest linear"] for [t in "1 8"] sprintf("$tmp/size-%s-%s.dat", m, t) using 1:5 with linespoints title sprintf("%s tau %s", m, t)
unset multiplot
EOF
    fi
    rm -rf "$tmp"
    echo "eval.sh: charts written to $dir" >&2
}

if [[ -n "$charts_only" ]]; then
    charts "$charts_only"
    exit 0
fi

bench="$bin/svr-bench"
[[ -x "$bench" ]] || { echo "eval.sh: $bench not found (build svr-bench, or give --bin)" >&2; exit 1; }
mkdir -p "$out" "$work" "$out/images"
log="$out/eval.log"
: > "$log"
common=(--out "$out" --work "$work" --backend "$backend" --size "$size" --repeats "$repeats"
        --save-images "$out/images")
start=$(date +%s)

need_sample() {
    if [[ ! -e "$samples/$1" ]]; then
        echo "eval.sh: $samples/$1 missing (run scripts/fetch-samples.sh $samples)" >&2
        return 1
    fi
}

run() { # name, then svr-bench arguments
    local name="$1"; shift
    echo "== $name: svr-bench $*" | tee -a "$log" >&2
    local t0=$(date +%s)
    # One dataset failing must not stop the others (the run is unattended).
    if "$bench" --name "$name" "${common[@]}" "$@" 2>&1 | tee -a "$log" >&2; then
        echo "== $name done in $(( $(date +%s) - t0 )) s" | tee -a "$log" >&2
    else
        echo "== $name FAILED after $(( $(date +%s) - t0 )) s" | tee -a "$log" >&2
    fi
}

[[ "$datasets" == none ]] && datasets=""
IFS=, read -r -a list <<< "$datasets"
for d in "${list[@]+"${list[@]}"}"; do
    case "$d" in
        cranium-bone) need_sample cranium.nhdr && run cranium-bone --input "$samples/cranium.nhdr" --preset ct-bone --distance-sweep ;;
        cranium-spike)
            need_sample cranium.nhdr || continue
            # The same dataset as cranium-bone (built once).
            if [[ -d "$work/cranium-bone" ]]; then
                run cranium-spike --dataset "$work/cranium-bone" --preset ct-spike
            else
                run cranium-spike --input "$samples/cranium.nhdr" --preset ct-spike
            fi ;;
        mri) need_sample ch2.nii.gz && run mri --input "$samples/ch2.nii.gz" --preset mri ;;
        aal) need_sample aal.nii.gz && run aal --input "$samples/aal.nii.gz" --preset labels ;;
        mri-float32 | atlas-int16)
            # The samples in other voxel types, made here (scripts/make-eval-variants.py).
            need_sample ch2.nii.gz && need_sample aal.nii.gz || continue
            python3 "$root/scripts/make-eval-variants.py" "$samples" "$work/variants" >&2
            if [[ "$d" == mri-float32 ]]; then
                run mri-float32 --input "$work/variants/mri-float32.nii.gz" --preset mri
            else
                run atlas-int16 --input "$work/variants/atlas-int16.nii.gz" --kind label --preset labels
            fi ;;
        labels-phantom) run labels-phantom --input "phantom:labels:${phantom}x${phantom}x${phantom}" --preset labels --distance-sweep ;;
        sheets) run sheets --input "phantom:sheets:${phantom}x${phantom}x${phantom}" --tf "$root/tests/bench/eval/tf/sheets.json" ;;
        *) echo "eval.sh: unknown dataset $d" >&2; exit 2 ;;
    esac
done
if [[ -n "$scaling" && "$scaling" != none ]]; then
    echo "== scaling: $scaling" | tee -a "$log" >&2
    "$bench" --scaling "$scaling" --out "$out" --work "$work" --backend "$backend" --size "$size" \
        --repeats "$repeats" 2>&1 | tee -a "$log" >&2 || echo "== scaling FAILED" | tee -a "$log" >&2
fi
echo "== all done in $(( $(date +%s) - start )) s" | tee -a "$log" >&2

charts "$out"
if [[ $pack == 1 ]]; then
    tar -C "$(dirname "$out")" -czf "$out.tar.gz" "$(basename "$out")"
    echo "eval.sh: packed $out.tar.gz" >&2
fi
