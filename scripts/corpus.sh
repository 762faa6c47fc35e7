#!/usr/bin/env bash
# The real corpus: `avis check` on every mesh of libcgal-demo's data set (every algorithm against
# the z-buffer at one sample per pixel, exact depth ties told apart), then a table: how many meshes
# render with every algorithm, disagreements, the slowest, the largest.
#   bash scripts/corpus.sh [DATA_DIR]     default libcgal-demo's meshes (scripts/cgal_data.sh: unpacked once
#                                         into ${XDG_CACHE_HOME:-~/.cache}/avis/cgal-data, where avis bench looks)
#   AVIS=path/to/avis  SIZE=WxH (default 200x150)  TIMEOUT=seconds per mesh (default 600)
#   OUT=dir (default corpus-out: one check JSON per mesh, corpus.csv, summary.md)
#   CHECK_ARGS="..." extra flags for avis check (e.g. --no-exact: ids only, no exact coverage)
set -uo pipefail
cd "$(dirname "$0")/.."
data="${1:-$(bash scripts/cgal_data.sh)}"
avis="${AVIS:-build/cli/avis}"
size="${SIZE:-200x150}"
out="${OUT:-corpus-out}"
mkdir -p "$out"
echo "mesh,facets,exit,seconds,differing,ties,real,failed_algorithms,exact_differing,exact_max_px2" > "$out/corpus.csv"
for mesh in "$data"/*.off "$data"/*.obj "$data"/*.ply "$data"/*.stl; do
  [ -f "$mesh" ] || continue
  name=$(basename "$mesh")
  json="$out/$name.json"
  rm -f "$json"
  start=$(date +%s.%N)
  timeout "${TIMEOUT:-600}" "$avis" check "$mesh" --size "$size" -q --max-print 5 ${CHECK_ARGS:-} --json "$json" >"$out/$name.txt" 2>&1
  code=$?
  secs=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
  if [ -f "$json" ]; then
    python3 - "$json" "$name" "$code" "$secs" >>"$out/corpus.csv" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
alg = j["algorithms"]
failed = [a["name"] for a in alg if "error" in a]
ok = [a for a in alg if "error" not in a]
ex = j.get("exact_coverage", {}).get("compared", [])
exd = sum(c["differing"] for c in ex) if ex else ""
exm = max((c["max_diff_px2"] for c in ex), default="")
print(f'{sys.argv[2]},{j["facets"]},{sys.argv[3]},{float(sys.argv[4]):.2f},{sum(a["differing"] for a in ok)},'
      f'{sum(a["ties"] for a in ok)},{sum(a["real"] for a in ok)},{" ".join(failed)},{exd},{exm}')
PY
  else
    echo "$name,,$code,$secs,,,,(no report: $(head -c 120 "$out/$name.txt" | tr ',\n' ';  '))" >> "$out/corpus.csv"
  fi
  echo "corpus: $name exit $code (${secs}s)"
done
python3 - "$out/corpus.csv" > "$out/summary.md" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
rep = [r for r in rows if r["facets"]]
allok = [r for r in rep if not r["failed_algorithms"]]
agree = [r for r in allok if r["real"] == "0"]
print(f"meshes: {len(rows)}; loaded and checked: {len(rep)}; rendered by every algorithm: {len(allok)}; "
      f"no real disagreement: {len(agree)}")
print(f"samples differing: {sum(int(r['differing']) for r in rep)} (exact ties {sum(int(r['ties']) for r in rep)}, "
      f"real {sum(int(r['real']) for r in rep)})")
exact = [r for r in rep if r["exact_differing"] != ""]
if exact:
    print(f"exact coverage compared on {len(exact)} meshes: agree within 1e-9 px^2 on "
          f"{sum(1 for r in exact if r['exact_differing'] == '0')}")
for r in rows:
    if not r["facets"] or r["real"] not in ("0", "") or r["failed_algorithms"] or r["exact_differing"] not in ("0", ""):
        print(f"  {r['mesh']}: exit {r['exit']}, real {r['real']}, failed {r['failed_algorithms']}, "
              f"exact differing {r['exact_differing']} (max {r['exact_max_px2']} px^2)")
slow = sorted(rep, key=lambda r: -float(r["seconds"]))[:3]
big = sorted(rep, key=lambda r: -int(r["facets"]))[:3]
print("slowest: " + ", ".join(f"{r['mesh']} {float(r['seconds']):.1f} s ({r['facets']} facets)" for r in slow))
print("largest: " + ", ".join(f"{r['mesh']} {r['facets']} facets ({float(r['seconds']):.1f} s)" for r in big))
PY
cat "$out/summary.md"
