#!/usr/bin/env bash
# The benchmark of exact area coverage (--aa exact, BSP front to back through the coverage
# accumulator) against the z-buffer at 1x1, 2x2, 4x4 and 8x8 supersampling (box filter), on
# libcgal-demo meshes at several sizes. One `avis render` process per configuration, so that GNU
# time's maximum resident set size is that run's peak memory. The error of each supersampled image
# is the max and mean absolute difference of its linear RGB (PFM) from the exact image.
#
#   AVIS=build/cli/avis bash scripts/exact_bench.sh
#   MESHES="bunny00" SIZES="1024" NS="4" bash scripts/exact_bench.sh
#
# Writes $OUT/results.csv and prints it as a Markdown table. Runs whose sample count (size^2 N^2)
# exceeds MAX_SAMPLES are skipped (8x8 at 2048^2 is 268M samples, about 10 GB of sample buffers).
set -euo pipefail
AVIS=${AVIS:-build/cli/avis}
DATA=${DATA:-$(bash scripts/cgal_data.sh)}
MESHES=${MESHES:-"bunny00 armadillo ChineseDragon-10kv"}
SIZES=${SIZES:-"256 512 1024 2048"}
NS=${NS:-"1 2 4 8"}
THREADS=${THREADS:-1}
MAX_SAMPLES=${MAX_SAMPLES:-67108864}
OUT=${OUT:-exact-bench}
mkdir -p "$OUT"
csv="$OUT/results.csv"
echo "mesh,facets,size,mode,seconds,view_seconds,peak_rss_mb,max_err,mean_err" >"$csv"

# max and mean |a - b| over the floats of two PFM files of the same shape
pfm_err() {
    python3 - "$1" "$2" <<'EOF'
import sys, array
def read(p):
    with open(p, 'rb') as f:
        kind = f.readline().strip(); dims = f.readline().split(); scale = float(f.readline())
        a = array.array('f'); a.frombytes(f.read())
        if scale > 0: a.byteswap()
        return a
a, b = read(sys.argv[1]), read(sys.argv[2])
assert len(a) == len(b)
d = [abs(x - y) for x, y in zip(a, b)]
print(f"{max(d):.3g},{sum(d) / len(d):.3g}")
EOF
}

# run NAME ARGS...: one render; sets RUN to "seconds,view_seconds,peak_rss_mb": the process's wall
# time, the time of the view (--stats total minus load and the view-independent BSP build), and
# GNU time's maximum resident set size
run() {
    local name=$1
    shift
    /usr/bin/time -f "%e %M" -o "$OUT/$name.time" "$AVIS" render "$@" --threads "$THREADS" --shading flat \
        --quiet --stats "$OUT/$name.json" >/dev/null
    read -r wall rss <"$OUT/$name.time"
    local view
    view=$(python3 -c "import json,sys; t=json.load(open(sys.argv[1]))['time']; print('%.3f' % (t['total'] - t.get('load', 0) - t.get('build', 0)))" "$OUT/$name.json")
    RUN="$wall,$view,$((rss / 1024))"
}

for m in $MESHES; do
    mesh="$DATA/$m.off"
    facets=$("$AVIS" info "$mesh" | awk '/facets/ {print $2; exit}')
    for s in $SIZES; do
        run "$m-$s-exact" "$mesh" --size "${s}x$s" --algo bsp --aa exact -o "$OUT/$m-$s-exact.pfm"
        echo "$m,$facets,$s,exact,$RUN,0,0" >>"$csv"
        for n in $NS; do
            if ((s * s * n * n > MAX_SAMPLES)); then continue; fi
            aa=ssaa:$n
            if ((n == 1)); then aa=none; fi
            run "$m-$s-zb$n" "$mesh" --size "${s}x$s" --algo zbuffer --aa "$aa" -o "$OUT/$m-$s-zb$n.pfm"
            echo "$m,$facets,$s,zbuffer-${n}x$n,$RUN,$(pfm_err "$OUT/$m-$s-zb$n.pfm" "$OUT/$m-$s-exact.pfm")" >>"$csv"
            rm -f "$OUT/$m-$s-zb$n.pfm"
        done
        rm -f "$OUT/$m-$s-exact.pfm"
    done
done

echo "| mesh | facets | size | mode | seconds (process) | seconds (view) | peak RSS (MB) | max error | mean error |"
echo "|---|---|---|---|---|---|---|---|---|"
tail -n +2 "$csv" | awk -F, '{ printf "|"; for (i = 1; i <= NF; ++i) printf " %s |", $i; printf "\n" }'
