#!/usr/bin/env bash
# Regenerates docs/BENCHMARKS.md: installs what the benchmarks need when missing (Debian packages,
# the peers Embree 3 and OSMesa included), configures a Release build with the peers in
# build-bench/, runs the benchmarks and writes the tables, each with the machine, the build, the
# date and the exact command it came from. The part of docs/BENCHMARKS.md below the history marker
# (earlier measurements) is kept as it is.
#
#   bash scripts/benchmarks.sh            # the full set (long: tens of minutes on 2 cores)
#   QUICK=1 bash scripts/benchmarks.sh    # smaller sizes and fewer repeats: a few minutes
#
# BUILD_DIR (default build-bench), OUT (raw results, default $BUILD_DIR/results), DATA (the
# libcgal-demo meshes, default scripts/cgal_data.sh's: unpacked once into ~/.cache/avis/cgal-data),
# THREADS (default 1: every renderer, avis and peers, on one thread), DOC (default docs/BENCHMARKS.md).
set -euo pipefail
cd "$(dirname "$0")/.."

QUICK=${QUICK:-0}
BUILD_DIR=${BUILD_DIR:-build-bench}
OUT=${OUT:-$BUILD_DIR/results}
DATA=${DATA:-}
THREADS=${THREADS:-1}
DOC=${DOC:-docs/BENCHMARKS.md}

packages=(build-essential cmake pkg-config libcgal-dev libgmp-dev libmpfr-dev libboost-dev libopenmesh-dev
          libglm-dev catch2 libtbb-dev libcli11-dev nlohmann-json3-dev libpng-dev libcgal-demo
          libembree-dev libosmesa6-dev python3 time)
source scripts/install_missing.sh
install_missing "${packages[@]}"
[ -n "$DATA" ] || DATA=$(bash scripts/cgal_data.sh)
[ -f "$DATA/bunny00.off" ] || { echo "benchmarks: no bunny00.off in $DATA" >&2; exit 1; }

cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DAVIS_BENCH_PEERS=ON -DAVIS_TESTS=OFF >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)" --target avis peers_bench shadow_bench bsp_bench exact_bench texture_bench draw_bench
B=$BUILD_DIR
mkdir -p "$OUT"
rm -f "$OUT"/*.json "$OUT"/*.csv "$OUT"/commands.tsv

# run NAME CMD...: runs CMD with its stdout in $OUT/NAME and its stderr in $OUT/NAME.log, and records
# the command line, the UTC date and the load average before it in $OUT/commands.tsv.
run() {
  local name=$1
  shift
  echo "benchmarks: $name: $*"
  printf '%s\t%s\t%s\t%s\n' "$name" "$(date -u +%Y-%m-%dT%H:%M:%SZ)" "$(cut -d' ' -f1-3 /proc/loadavg)" "$*" >>"$OUT/commands.tsv"
  "$@" >"$OUT/$name" 2>"$OUT/$name.log"
}

CAMERA=(--eye 1.2,0.5,1.6 --target 0,0,0 --up 0,1,0 --fov 40)
if [ "$QUICK" = 1 ]; then
  REPEAT=1; FRAMES=3; LEVELS="3 5"; SIZES=320x240,640x480; BENCH_FLAGS=(--quick); SHADOW_FLAGS=(--quick); BSP_FLAGS=(--quick --max-soup 10000)
  PEER_MESHES="fandisk bunny00"
  SCALE_SCENES=bumpy:10000,bumpy:100000,bumpy:1000000; SCALE_SIZES=512x512,1024x1024,2048x2048; SCALE_1M=bumpy:1000000
else
  REPEAT=3; FRAMES=10; LEVELS="2 3 4 5"; SIZES=640x480,1280x960; BENCH_FLAGS=(); SHADOW_FLAGS=(--repeat 2 --size 512); BSP_FLAGS=()
  PEER_MESHES="fandisk bunny00 armadillo ChineseDragon-10kv elephant knot1"
  SCALE_SCENES=bumpy:10000,bumpy:31623,bumpy:100000,bumpy:316228,bumpy:1000000
  SCALE_SIZES=512x512,1024x1024,2048x2048,4096x4096; SCALE_1M=bumpy:1000000
fi

# 1. The exact coverage, the z-buffer and their peers on bunny00 at 1024^2 from one camera.
run peers_bunny00.json "$B/bench/peers_bench" "$DATA/bunny00.off" 1024x1024 "${CAMERA[@]}" --ns 2,4 \
    --repeat "$REPEAT" --frames "$FRAMES" --threads "$THREADS"
# 1b. The z-buffer and its peers on a 1M-facet mesh (bumpy sphere) at 1024^2, without avis's exact
#     coverage (--no-exact: the BSP build of 1M facets takes long); best of 3 even when QUICK: the
#     first frame of a 1M-facet scene faults its buffers in (4x the later ones).
run peers_bumpy1M.json "$B/bench/peers_bench" "gen:bumpy:1000000" 1024x1024 --ns 4 --no-exact \
    --repeat 3 --frames "$FRAMES" --threads "$THREADS"
# 2. The same on a generated closed sphere (icosphere: 20 * 4^level triangles) at rising facet counts.
for l in $LEVELS; do
  run "peers_icosphere_$l.json" "$B/bench/peers_bench" "gen:icosphere:$l" 1024x1024 --eye 1.2,0.5,1.6 --target 0,0,0 \
      --up 0,1,0 --fov 60 --ns 2,4 --repeat "$REPEAT" --frames "$FRAMES" --threads "$THREADS"
done
# 3. avis bench with the peers: z-buffer, BSP, scanline at 1 spp against llvmpipe, supersampling
#    against Embree, on the generated scenes and a few meshes (fitted cameras).
mkdir -p "$OUT/meshes"
rm -f "$OUT"/meshes/*
for m in $PEER_MESHES; do ln -sf "$(realpath "$DATA/$m.off")" "$OUT/meshes/$m.off"; done
run bench_peers.txt "$B/cli/avis" bench --peers "${BENCH_FLAGS[@]}" --data "$OUT/meshes" --algos zbuffer,bsp,scanline \
    --aa none,ssaa:2,ssaa:4 --shadows none --sizes "$SIZES" --threads "$THREADS" --out "$OUT/bench" --quiet
# 4. Shadows: volumes and maps against no shadows per algorithm.
run shadows.json "$B/bench/shadow_bench" --meshes "$DATA" "${SHADOW_FLAGS[@]}" --threads "$THREADS" --csv "$OUT/shadows.csv"
# 4b. Object-space shadows: the light pass once, then the exact render per view against no shadows
#     on bunny00 on a floor, with 1, 2 and 4 lights, and the light pass against facets on bumpy
#     spheres next to the BSP build of the same scenes.
if [ "$QUICK" = 1 ]; then OBJ_FACETS=1000,10000,100000; else OBJ_FACETS=1000,10000,100000,300000; fi
run shadows_object.json "$B/bench/shadow_bench" --meshes "$DATA" --only bunny00 --no-samples \
    --exact-sizes 512,2048 --repeat 2 --threads "$THREADS" --light-pass-facets "$OBJ_FACETS" --lights 1,2,4
#    and every sample algorithm with object-space shadows against none, bunny00 on a floor.
for n in 512 1024; do
  run shadows_object_samples_$n.json "$B/bench/shadow_bench" --meshes "$DATA" --only bunny00 --methods none,object \
      --all-algos --size $n --repeat 3 --threads "$THREADS" --exact-sizes 64 --light-pass-facets 1000 --lights 1
done
# 5. The BSP build per heuristic.
run bsp.json "$B/bench/bsp_bench" --meshes "$DATA" "${BSP_FLAGS[@]}"
#    and the default heuristic on every libcgal-demo mesh: the distribution of fragments per facet.
run bsp_corpus.json "$B/bench/bsp_bench" --corpus --meshes "$DATA"
# 6. Exact coverage at scale (the default producer, tiles): time against facets on closed bumpy
#    spheres at 1024^2, against pixels on bunny00, and the largest sphere alone (peak memory, back
#    faces culled or not) on 1 and 2 threads.
run scale_facets.txt "$B/cli/avis" bench --algos tiles --aa exact --shadows none --scenes "$SCALE_SCENES" \
    --sizes 1024x1024 --threads "$THREADS" --out "$OUT/scale_facets" --quiet
run scale_pixels.txt "$B/cli/avis" bench --algos tiles --aa exact --shadows none --scenes "$DATA/bunny00.off" \
    --sizes "$SCALE_SIZES" --threads "$THREADS" --out "$OUT/scale_pixels" --quiet
for t in 1 2; do
  run "exact_large_t$t.json" "$B/bench/exact_bench" --gen "$SCALE_1M" 1024x1024 --order tiles --cull-both --repeat 1 --threads "$t"
done
# 7. The course's other two families, depth sort (priority) and Warnock (subdivision), per mesh at
#    one size, with their counters (--stats): windows per pixel, splits per piece; exact Warnock
#    beside the exact BSP.
FAMILY_SIZE=512x512
[ "$QUICK" = 1 ] && FAMILY_SIZE=320x240
# Meshes from 5k to 75k facets (rows sorted by facets: time against facets).
FAMILY_MESHES="elephant fandisk ChineseDragon-10kv bunny00"
[ "$QUICK" = 1 ] || FAMILY_MESHES="elephant fandisk ChineseDragon-10kv armadillo bunny00"
for m in $FAMILY_MESHES; do
  for a in zbuffer warnock depthsort; do
    run "family_${m}_${a}.txt" "$B/cli/avis" render "$DATA/$m.off" --size "$FAMILY_SIZE" --algo "$a" --threads "$THREADS" \
        --stats "$OUT/family_${m}_${a}.json" -o "$OUT/family.png" --quiet
  done
  for a in tiles bsp warnock; do
    run "family_${m}_exact_${a}.txt" "$B/cli/avis" render "$DATA/$m.off" --size "$FAMILY_SIZE" --aa exact --algo "$a" \
        --threads "$THREADS" --stats "$OUT/family_${m}_exact_${a}.json" -o "$OUT/family.png" --quiet
  done
done

run texture.json "$B/bench/texture_bench" --size 320x200 --texture 256
# 8. The exact hidden-line drawing (avis draw): bunny00 and the 1M-facet closed bumpy sphere at
#    800x600 (the fitted camera), after loading.
run draw.json "$B/bench/draw_bench" "$DATA/bunny00.off" --gen "$SCALE_1M" --size 800x600 --repeat 3 --threads "$THREADS"

python3 - "$OUT" "$BUILD_DIR" "$DOC" "$QUICK" <<'EOF'
import csv, json, os, re, sys
out, build_dir, doc, quick = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4] == "1"
MARK = "<!-- Earlier measurements: everything below this line is kept by scripts/benchmarks.sh. -->"

commands = {}
for line in open(os.path.join(out, "commands.tsv")):
    name, date, load, cmd = line.rstrip("\n").split("\t")
    commands[name] = (date, load, cmd)

cache = {}
for line in open(os.path.join(build_dir, "CMakeCache.txt")):
    m = re.match(r"([A-Za-z_]+):[A-Z]+=(.*)", line.strip())
    if m: cache[m.group(1)] = m.group(2)
flags = " ".join(x for x in [cache.get("CMAKE_CXX_FLAGS", ""), cache.get("CMAKE_CXX_FLAGS_RELEASE", ""), "-frounding-math"] if x)

def load(name):
    p = os.path.join(out, name)
    try:
        return json.load(open(p))
    except Exception:
        return None

def fmt(v, digits=3):
    if v is None: return ""
    if isinstance(v, str): return v
    if v == 0: return "0"
    a = abs(v)
    if a >= 100: return "%.0f" % v
    if a >= 1: return "%.*f" % (max(0, digits - 1 - int(len(str(int(a))) - 1)), v)
    return "%.*g" % (digits, v)

def pct(v):
    return "" if v is None else "%.4f%%" % (100 * v)

def table(head, rows):
    s = "| " + " | ".join(head) + " |\n|" + "---|" * len(head) + "\n"
    for r in rows: s += "| " + " | ".join(str(x) for x in r) + " |\n"
    return s

def about(name, machine=None, extra=""):
    date, load_avg, cmd = commands.get(name, ("", "", ""))
    m = machine or {}
    s = ""
    if m:
        s += "Machine: %s, %s cores. Build: %s (`%s`), avis %s, CGAL %s, TBB %s, GLM %s%s.  \n" % (
            m.get("cpu", "?"), m.get("nproc", "?"), m.get("compiler", "?"), flags, m.get("avis", "?"),
            m.get("cgal", "?"), m.get("tbb", "?"), m.get("glm", "?"), extra)
    s += "Run %s, load average before it %s. Command (from the repository root):\n\n```sh\n%s\n```\n" % (date, load_avg, cmd)
    return s

first_machine = None
for n in ["peers_bunny00.json"]:
    j = load(n)
    if j: first_machine = j["machine"]

md = ["# Benchmarks\n",
      "Generated by `%sbash scripts/benchmarks.sh` (it installs what it needs, builds avis Release with the peers "
      "in `build-bench/` and rewrites this file above the history marker; `QUICK=1` for a short run). Every "
      "renderer runs on %s. Times are wall-clock seconds of one process on a shared machine: compare the "
      "ratios within a table (same run), not figures across tables. Flat shading unless said otherwise.\n"
      % ("QUICK=1 " if quick else "", "one thread (`THREADS=1`)" if os.environ.get("THREADS", "1") == "1" else "%s threads" % os.environ.get("THREADS")),
      "Peers: **Embree 3** traces rays from the near to the far plane of avis's camera through the same "
      "N x N sub-pixel positions as avis's `ssaa:N` (occlusion rays for the coverage, one closest-hit ray at "
      "each pixel centre for the id, its primID mapped to the facet id); its BVH is built once per scene "
      "(*build*). **llvmpipe** (Mesa, through OSMesa, OpenGL 3.3+ core) draws one VBO of the triangulated "
      "facets with avis's view-projection matrix: a flat-shaded colour plus the facet id in an integer "
      "colour attachment at 1 spp, and the coverage with MSAA (resolved by a blit); a frame is clear, draw "
      "(and resolve) and `glFinish`, the best of warm frames after an untimed one; the VBO upload is its "
      "*build*. *ids agreement*: fraction of pixel centres with the same facet id as avis's z-buffer at "
      "1 spp (background included). *alpha diff*: mean |alpha difference| per pixel against avis's exact "
      "coverage (`--aa exact`). avis's *exact (tiles)* time is the view (`tiles_exact_map` + `render_exact`: "
      "no preprocessing), *exact (bsp)* the view (`bsp_exact_map` + `render_exact`) with the BSP tree built "
      "once (its *build*).\n"]

def peers_section(j, name, title):
    p = j.get("peers", {})
    extra = ", Embree %s, %s" % (p.get("embree", "absent"), p.get("llvmpipe", "llvmpipe absent"))
    s = "### %s\n\n" % title + about(name, j["machine"], extra) + "\n"
    s += "%s, %s facets (%s triangles), %dx%d, camera `%s`.\n\n" % (os.path.basename(j["mesh"]), j["facets"],
         p.get("triangles", "?"), j["size"][0], j["size"][1], j["camera"])
    rows = []
    for r in j["rows"]:
        rows.append([r["renderer"], r["mode"], fmt(r["seconds"]), fmt(r.get("cpu_seconds")), fmt(r.get("build_seconds")),
                     pct(r.get("ids_agreement")), fmt(r.get("alpha_mean_abs_diff"))])
    s += table(["renderer", "mode", "seconds", "CPU s", "build (s)", "ids agreement", "alpha diff"], rows) + "\n"
    rows = [[c["avis"], fmt(c["avis_seconds"]), c["peer"], fmt(c["peer_seconds"]),
             "**%s**" % fmt(c.get("ratio_to_embree", c.get("ratio_to_llvmpipe"))), fmt(c.get("cpu_ratio"))]
            for c in j["comparisons"]]
    s += table(["avis", "avis (s)", "peer", "peer (s)", "ratio avis / peer", "CPU ratio"], rows) + "\n"
    for n in j.get("notes", []): s += "Note: %s\n\n" % n
    return s

md.append("## Exact coverage and the sampled renderers against the peers\n")
j = load("peers_bunny00.json")
if j: md.append(peers_section(j, "peers_bunny00.json", "bunny00, 1024^2"))
j = load("peers_bumpy1M.json")
if j: md.append(peers_section(j, "peers_bumpy1M.json", "A 1M-facet bumpy sphere, 1024^2, z-buffer only (`--no-exact`: alpha against the z-buffer at 1 spp)"))

# The closed sphere at rising facet counts: one row per level.
levels = sorted((int(re.match(r"peers_icosphere_(\d+)\.json", f).group(1)) for f in os.listdir(out)
                 if re.match(r"peers_icosphere_\d+\.json$", f)))
if levels:
    md.append("### A generated closed sphere at rising facet counts (icosphere, 1024^2)\n")
    j0 = load("peers_icosphere_%d.json" % levels[0])
    md.append(about("peers_icosphere_%d.json" % levels[0], j0["machine"]).replace("Command", "First command") + "\n")
    md.append("The BSP of a convex closed mesh is a chain (every facet's plane leaves all the others on one side), "
              "so its build grows as the square of the facets.\n")
    md.append("Camera `%s`; the other levels change `gen:icosphere:L` only. Times in seconds; the ratio is "
              "avis / peer.\n\n" % j0["camera"])
    rows = []
    for l in levels:
        j = load("peers_icosphere_%d.json" % l)
        if not j: continue
        r = {(x["renderer"], x["mode"]): x for x in j["rows"]}
        g = lambda a, b, k="seconds": r.get((a, b), {}).get(k)
        ratio = lambda a, b: fmt(a / b) if a and b else ""
        ex, e2, e4 = g("avis", "exact (bsp)"), g("embree", "2x2"), g("embree", "4x4")
        z1, l1, z4 = g("avis", "zbuffer none"), g("llvmpipe", "1 spp"), g("avis", "zbuffer ssaa:4")
        rows.append([l, j["facets"], fmt(g("avis", "exact (bsp)", "build_seconds")), fmt(ex),
                     fmt(g("embree", "1x1", "build_seconds")), fmt(e2), fmt(e4), ratio(ex, e2), ratio(ex, e4),
                     fmt(z4), ratio(z4, e4), fmt(z1), fmt(l1), ratio(z1, l1),
                     fmt(g("embree", "4x4", "alpha_mean_abs_diff")), pct(g("llvmpipe", "1 spp", "ids_agreement"))])
    md.append(table(["level", "facets", "BSP build", "exact", "Embree build", "Embree 2x2", "Embree 4x4",
                     "exact / 2x2", "exact / 4x4", "zbuffer ssaa:4", "ssaa:4 / 4x4", "zbuffer 1 spp",
                     "llvmpipe 1 spp", "zbuffer / llvmpipe", "Embree 4x4 alpha diff", "llvmpipe ids agreement"], rows) + "\n")

# avis bench --peers: pivot per scene and size.
bj = load("bench/bench.json")
if bj:
    rows = bj["rows"]
    algos = ["zbuffer", "bsp", "scanline"]
    def pick(scene, w, h, aa, algo):
        for r in rows:
            if r["scene"] == scene and r["width"] == w and r["height"] == h and r["aa"] == aa and r["algorithm"] == algo:
                return r
        return None
    keys = []
    for r in rows:
        k = (r["scene"], r["facets"], r["width"], r["height"])
        if k not in keys: keys.append(k)
    md.append("## z-buffer, BSP and scanline at 1 spp against llvmpipe\n")
    md.append(about("bench_peers.txt", bj["machine"]) + "\n")
    md.append("`avis bench --peers`: each scene from the fitted camera (fov 40), Phong shading for avis (the "
              "peers shade flat), no shadows. Times in seconds; *x* = avis / llvmpipe (`ratio_to_llvmpipe`); "
              "ids: agreement of the avis algorithm's ids with llvmpipe's.\n\n")
    t = []
    for (scene, facets, w, h) in keys:
        lp = next((r for r in rows if r["scene"] == scene and r["width"] == w and r["aa"] == "none"
                   and r["algorithm"].startswith("llvmpipe")), None)
        if not lp: continue
        line = [scene, facets, "%dx%d" % (w, h), fmt(lp["render_s"])]
        for a in algos:
            r = pick(scene, w, h, "none", a)
            line += [fmt(r["render_s"]) if r else "", fmt(r.get("ratio_to_llvmpipe")) if r else "",
                     pct(r.get("ids_agreement_llvmpipe")) if r else ""]
        t.append(line)
    head = ["scene", "facets", "size", "llvmpipe"]
    for a in algos: head += [a, "x", "ids"]
    md.append(table(head, t) + "\n")
    md.append("## Supersampling against Embree\n")
    md.append("Same run. Embree traces N x N coverage rays per pixel at the sub-pixel positions of `ssaa:N`; "
              "*x* = avis / Embree (`ratio_to_embree`); alpha: mean |alpha difference| between the avis "
              "algorithm's frame and Embree's (0 where both take the same samples and agree).\n\n")
    t = []
    for (scene, facets, w, h) in keys:
        for aa in ["ssaa:2", "ssaa:4"]:
            em = next((r for r in rows if r["scene"] == scene and r["width"] == w and r["aa"] == aa
                       and r["algorithm"].startswith("embree")), None)
            if not em: continue
            line = [scene, facets, "%dx%d" % (w, h), aa, fmt(em["render_s"]), fmt(em["build_s"])]
            for a in algos:
                r = pick(scene, w, h, aa, a)
                line += [fmt(r["render_s"]) if r else "", fmt(r.get("ratio_to_embree")) if r else "",
                         fmt(r.get("alpha_diff_embree")) if r else ""]
            t.append(line)
    head = ["scene", "facets", "size", "aa", "Embree", "Embree build"]
    for a in algos: head += [a, "x", "alpha"]
    md.append(table(head, t) + "\n")

# Shadows.
sj = load("shadows.json")
if sj:
    md.append("## Shadows\n")
    md.append(about("shadows.json", sj["machine"]) + "\n")
    md.append("Each mesh on a floor quad, one point light, %s^2, Phong, best of %s; *x* = time with shadows / "
              "time without, same algorithm; map N: light-0 shadow samples differing from the z-buffer with "
              "volumes.\n\n" % (sj.get("size"), sj.get("repeat")))
    t = []
    for m in sj.get("meshes", []):
        runs = m.get("runs", [])
        def g(algo, method, ms=None):
            for r in runs:
                if r["algorithm"] == algo and r["shadows"] == method and (ms is None or r.get("map_size") == ms):
                    return r
            return None
        line = ["%s (%s)" % (m["mesh"].replace(".off", ""), m["facets"])]
        for a in ["zbuffer", "scanline", "bsp"]:
            n, v, mp = g(a, "none"), g(a, "volume"), g(a, "map", 2048)
            line += [fmt(n["total_seconds"]) if n else "", ("x%s" % fmt(v["ratio_to_no_shadows"], 2)) if v else "",
                     ("x%s" % fmt(mp["ratio_to_no_shadows"], 2)) if mp else ""]
        maps = sorted({r.get("map_size") for r in runs if r["algorithm"] == "zbuffer" and r["shadows"] == "map" and r.get("map_size")})
        line.append(" / ".join("%d: %s" % (ms, g("zbuffer", "map", ms).get("samples_differing_from_volume", "")) for ms in maps))
        t.append(line)
    md.append(table(["mesh (facets)", "zbuffer none (s)", "volume", "map 2048", "scanline none (s)", "volume",
                     "map 2048", "bsp none (s)", "volume", "map 2048", "map size: samples differing"], t) + "\n")

# Object-space shadows.
oj = load("shadows_object.json")
if oj:
    md.append("## Object-space shadows\n")
    md.append(about("shadows_object.json", oj.get("machine")) + "\n")
    md.append("`--shadows object`: the light pass (every facet split into lit and shadowed fragments, once per "
              "scene and lights), then per view the exact render (tiles) cut by the fragments, against the same "
              "render without shadows; bunny00 on a floor quad, one point light, Phong, best of %s. *per view* = "
              "(view with shadows) / (view without); *with light pass* adds the light pass to one view.\n\n"
              % oj.get("repeat", 2))
    t = []
    for m in oj.get("meshes", []):
        e = m.get("exact") or {}
        fr = e.get("fragments", {})
        for r in e.get("runs", []):
            t.append(["%s (%s)" % (m["mesh"], m["facets"]), "%d^2" % r["size"], fmt(e.get("light_pass_seconds")),
                      fmt(fr.get("fragments_per_piece")), fmt(r["no_shadows_seconds"]), fmt(r["object_view_seconds"]),
                      fmt(r["object_split_seconds"]), "x" + fmt(r["ratio_per_view"], 2),
                      "x" + fmt(r["ratio_with_light_pass"], 2)])
    md.append(table(["mesh (facets)", "size", "light pass (s)", "fragments / piece", "no shadows (s)",
                     "object, per view (s)", "of which split (s)", "per view", "with light pass"], t) + "\n")
    t = []
    for m in oj.get("meshes", []):
        for r in m.get("light_counts", []):
            t.append(["%s (%s)" % (m["mesh"], m["facets"]), r["lights"], fmt(r["light_pass_seconds"]),
                      fmt(r["light_pass_cpu_seconds"]), "%d^2" % r["size"], fmt(r["no_shadows_seconds"]),
                      fmt(r["object_view_seconds"]), "x" + fmt(r["ratio_per_view"], 2)])
    if t:
        md.append("Against the number of lights (the light turned about the vertical through the scene's centre):\n\n")
        md.append(table(["mesh (facets)", "lights", "light pass (s)", "light pass CPU (s)", "size", "no shadows (s)",
                         "object, per view (s)", "per view"], t) + "\n")
    lp = oj.get("light_pass", [])
    if lp:
        t = [[l["facets"], fmt(l["seconds"]), fmt(l.get("cpu_seconds")), fmt(l.get("bsp_build_seconds")),
              fmt(l.get("bsp_build_cpu_seconds")), fmt(l["fragments_per_piece"])] for l in lp]
        md.append("Light pass against facets (bumpy spheres on a floor, one light), next to the BSP build of the "
                  "same scene:\n\n")
        md.append(table(["facets", "light pass (s)", "light pass CPU (s)", "BSP build (s)", "BSP build CPU (s)",
                         "fragments / piece"], t) + "\n")

# Sample algorithms with object-space shadows.
rows = []
for n in (512, 1024):
    j = load("shadows_object_samples_%d.json" % n)
    for m in (j or {}).get("meshes", []):
        runs = m.get("runs", [])
        for a in dict.fromkeys(r["algorithm"] for r in runs):
            no = next((r for r in runs if r["algorithm"] == a and r["shadows"] == "none"), None)
            ob = next((r for r in runs if r["algorithm"] == a and r["shadows"] == "object"), None)
            if no and ob:
                st = ob.get("shadow_stats", {})
                rows.append(["%d^2" % n, a, fmt(no["total_seconds"]), fmt(ob["total_seconds"]),
                             "x%s" % fmt(ob["ratio_to_no_shadows"], 2), st.get("shadowed_fragments_in_view", ""),
                             fmt(st.get("projection_seconds")), fmt(st.get("classify_seconds"))])
if rows:
    md.append("### Sample algorithms with object-space shadows\n")
    md.append(about("shadows_object_samples_512.json", first_machine) + "\n")
    md.append("bunny00 on its floor, one point light, Phong, best of 3: each algorithm with `--shadows object` (a "
              "sample's state read from the fragments of its facet; the light pass done once, not timed here) "
              "against the same algorithm without shadows. Only the shadowed fragments of facets partly in shadow "
              "are projected; a facet in shadow whole needs no geometry.\n\n")
    md.append(table(["size", "algorithm", "no shadows (s)", "object (s)", "x", "shadowed fragments projected",
                     "projection (s)", "lookup (s)"], rows) + "\n")

# BSP build.
bj = load("bsp.json")
if bj:
    md.append("## BSP build\n")
    md.append(about("bsp.json", bj.get("machine") if "compiler" in bj.get("machine", {}) else first_machine) + "\n")
    md.append("One core (`tbb::global_control`), per partition heuristic; fragments / facet is the growth "
              "of the tree.\n\n")
    t = []
    for mesh, hs in bj.get("meshes", {}).items():
        if not isinstance(hs, dict) or "error" in hs: continue
        for h, r in hs.items():
            if not isinstance(r, dict): continue
            t.append([mesh, h, r.get("input_facets", ""), fmt(r.get("fragments_per_facet")), r.get("depth_max", ""),
                      fmt(r.get("time_total")), fmt(r.get("cpu_seconds"))])
    for n, r in bj.get("soups", {}).items():
        if isinstance(r, dict) and "error" not in r:
            t.append(["soup:%s" % n, r.get("heuristic", ""), r.get("input_facets", ""), fmt(r.get("fragments_per_facet")),
                      r.get("depth_max", ""), fmt(r.get("time_total")), fmt(r.get("cpu_seconds"))])
    md.append(table(["mesh", "heuristic", "facets", "fragments / facet", "depth", "seconds", "CPU s"], t) + "\n")
    sc = bj.get("soup_scaling")
    if sc:
        md.append("Random triangle soups (%s): build time grows as n^%s, fragments as n^%s.\n\n" % (
            sc.get("heuristic"), fmt(sc.get("time_exponent")), fmt(sc.get("fragments_exponent"))))
    th = bj.get("threads", {})
    if th:
        md.append("### The build on 1 and 2 threads\n")
        md.append("The default heuristic, wall time of the whole build (prepare, build, round), the best of the "
                  "runs; the tree is the same on any number of threads.\n\n")
        t = []
        for name, r in th.items():
            if "error" in r: continue
            one, two = r.get("threads_1", {}), r.get("threads_2", {})
            ph = lambda x: "%s / %s / %s" % tuple(fmt(x.get("phases", {}).get(k)) for k in ("prepare", "build", "round"))
            t.append([name, r.get("facets", ""), fmt(one.get("fragments_per_facet")), fmt(one.get("seconds")), ph(one),
                      fmt(two.get("seconds")), ph(two), fmt(r.get("speedup"))])
        md.append(table(["scene", "facets", "fragments / facet", "1 thread (s)", "prepare / build / round",
                         "2 threads (s)", "prepare / build / round", "speed-up"], t) + "\n")

bc = (load("bsp_corpus.json") or {}).get("corpus", {})
dist = bc.get("distribution")
if dist:
    md.append("### Fragments per facet over the libcgal-demo meshes\n")
    md.append(about("bsp_corpus.json", first_machine) + "\n")
    md.append("The default heuristic (%s) on each of the %d meshes, one core, %s s in all: fragments per facet "
              "min %s, p10 %s, p25 %s, median %s, p75 %s, p90 %s, max %s; **%d of %d at most 1.6**. Below 1 where "
              "zero-area facets are dropped.\n\n" % (
                  dist["heuristic"], dist["meshes"], fmt(dist["seconds"]), fmt(dist["min"]), fmt(dist["p10"]),
                  fmt(dist["p25"]), fmt(dist["median"]), fmt(dist["p75"]), fmt(dist["p90"]), fmt(dist["max"]),
                  dist["at_most_1_6"], dist["meshes"]))
    edges, counts = dist["histogram"]["edges"], dist["histogram"]["counts"]
    labels = ["< %s" % edges[0]] + ["[%s, %s)" % (a, b) for a, b in zip(edges, edges[1:])] + [">= %s" % edges[-1]]
    md.append(table(["fragments / facet", "meshes"], [[l, c] for l, c in zip(labels, counts)]) + "\n")

# Exact coverage at scale.
sf, sp = load("scale_facets/bench.json"), load("scale_pixels/bench.json")
if sf or sp:
    md.append("## Exact coverage at scale (tiles)\n")
    md.append("`--aa exact` with its default producer, exact coverage by tiles (no preprocessing: the time is "
              "everything after loading), Phong shading, fitted camera, no shadows; the slopes are least-squares "
              "fits of log time against log facets / pixels. Plots: [time against facets](img/scale_facets.svg), "
              "[time against pixels](img/scale_pixels.svg).\n")
    for name, j, what in (("scale_facets.txt", sf, "facets"), ("scale_pixels.txt", sp, "pixels")):
        if not j: continue
        md.append(about(name, j["machine"]) + "\n")
        t = [[r["scene"], r["facets"], "%dx%d" % (r["width"], r["height"]), fmt(r["render_s"]), fmt(r.get("cpu_s"))]
             for r in j["rows"] if r["algorithm"] == "tiles"]
        md.append(table(["scene", "facets", "size", "seconds", "CPU s"], t) + "\n")
        sl = j.get("slopes", {}).get("tiles", {})
        md.append("Log-log slope of time against %s: **%s**.\n\n" % (what, fmt(sl.get("time_vs_" + what))))
        src = os.path.join(out, name.replace(".txt", ""), "time_vs_%s.svg" % what)
        if os.path.exists(src):
            os.makedirs(os.path.join(os.path.dirname(doc), "img"), exist_ok=True)
            open(os.path.join(os.path.dirname(doc), "img", "scale_%s.svg" % what), "w").write(open(src).read())
    t = []
    for n in (1, 2):
        j = load("exact_large_t%d.json" % n)
        if not j: continue
        for key, cull in (("best_time", "no"), ("best_time_culled", "yes")):
            b = j.get(key)
            if not b: continue
            t.append([j["mesh"], j["facets"], n, cull, fmt(b.get("project")), fmt(b.get("visibility")), fmt(b.get("merge")),
                      fmt(b.get("resolve")), fmt(b.get("total")), fmt(b.get("cpu"))])
        peak = fmt(j.get("peak_rss_mib"))
    if t:
        j = load("exact_large_t1.json")
        md.append("### The largest sphere alone, 1024^2, flat\n")
        md.append(about("exact_large_t1.json", j["machine"] if j else None) + "\n")
        md.append("`exact_bench --order tiles --cull-both`: each run once without and once with exact back-face culling "
                  "(`--cull-back-faces`); the same on 2 threads in a second process (`--threads 2`). Peak RSS of the "
                  "2-thread process (scene generated in memory, both runs): %s MiB.\n\n" % peak)
        md.append(table(["scene", "facets", "threads", "back faces culled", "project", "visibility", "merge",
                         "resolve", "total (s)", "CPU s"], t) + "\n")

# Depth sort and Warnock.
fam = sorted({n[len("family_"):].rsplit("_", 1)[0] for n in commands if n.startswith("family_") and "_exact_" not in n})
if fam:
    md.append("## Depth sort and Warnock\n")
    first = next(iter(n for n in commands if n.startswith("family_")))
    md.append(about(first, first_machine) + "\n")
    md.append("`avis render MESH --algo A` (and `--aa exact --algo A`) at %s, fitted camera, Phong, no shadows, "
              "one process per run (commands: `%s/commands.tsv`). Seconds: the whole render (`time.total` of "
              "`--stats`, loading included); windows / px: `warnock.windows_per_pixel`; splits / piece: "
              "`depthsort.splits_per_piece` (with swaps and cycles found).\n\n" % ("320x240" if quick else "512x512", out))
    t = []
    facets = lambda m: (load("family_%s_zbuffer.json" % m) or {}).get("scene", {}).get("facets", 0)
    for m in sorted(fam, key=facets):
        def js(a):
            return load("family_%s_%s.json" % (m, a)) or {}
        z, w, d, et, eb, ew = js("zbuffer"), js("warnock"), js("depthsort"), js("exact_tiles"), js("exact_bsp"), js("exact_warnock")
        tot = lambda j: j.get("time", {}).get("total")
        ds = d.get("render", {}).get("depthsort", {})
        t.append([m, z.get("scene", {}).get("facets", ""), fmt(tot(z)), fmt(tot(w)),
                  fmt(w.get("render", {}).get("warnock", {}).get("windows_per_pixel")), fmt(tot(d)),
                  fmt(ds.get("splits_per_piece")), ds.get("swaps", ""), ds.get("cycles", ""), fmt(tot(et)), fmt(tot(eb)), fmt(tot(ew)),
                  fmt(ew.get("render", {}).get("warnock_exact", {}).get("windows_per_pixel"))])
    md.append(table(["mesh", "facets", "zbuffer (s)", "warnock (s)", "windows / px", "depthsort (s)", "splits / piece",
                     "swaps", "cycles", "exact tiles (s)", "exact bsp (s)", "exact warnock (s)", "exact windows / px"], t) + "\n")

# Texture filters.
tx = load("texture.json")
if tx:
    md.append("## Texture filters\n")
    md.append("`texture_bench`: a %d^2 checkerboard (%d x %d squares, repeat) on a plane receding to the horizon, "
              "and the same plane turned by 35 degrees about the vertical, at 320x200, rendered by the z-buffer with "
              "each `--texture-filter` (colour = texture value). Error per pixel against `exact` (the mean of the "
              "nearest-texel texture over the pixel's square, in screen space), RMS over channels, for the pixels "
              "wholly on the plane, in bands of the compression rate C = max(Cu, Cv) (texels per pixel, grows with "
              "the distance). Cost: the filter alone per pixel (uv and footprint from the facet's map), fastest of 5 "
              "passes; memory of each prefiltered structure (doubles).\n" % (tx["texture"]["size"], tx["texture"]["checks"], tx["texture"]["checks"]))
    md.append(about("texture.json", tx.get("machine")))
    for sc in tx["scenes"]:
        bands = [b["band"] for b in sc["bands"]]
        md.append("### %s\n" % sc["scene"])
        rows = [["pixels", ""] + [str(b["pixels"]) for b in sc["bands"]]]
        for f in sc["error_vs_exact"]:
            rows.append([f["filter"], "%.4f / %.3f" % (f["rmse"], f["max"])] + ["%.4f" % b["rmse"] for b in f["bands"]])
        md.append(table(["filter", "RMSE / max, all"] + ["RMSE C " + b for b in bands], rows))
        e = sc["exact_vs_supersampling_64"]
        md.append("`exact` against 64x64 supersampling with nearest texels on %d pixels: mean %.4f, max %.4f.\n"
                  % (e["pixels"], e["mean_rms_channel_error"], e["max_rms_channel_error"]))
        md.append(table(["filter", "ns per pixel", "whole render (s)"],
                        [[c["filter"], "%.0f" % c["ns_per_pixel"], "%.3f" % c["render_seconds"]] for c in sc["cost"]]))
    t = tx["texture"]
    md.append(table(["structure", "bytes", "x base"], [[k, t[k + "_bytes"], "%.2f" % (t[k + "_bytes"] / t["base_bytes"])]
                                                       for k in ["base", "mipmap", "ripmap", "sat"]]))

dr = load("draw.json")
if dr:
    md.append("## Hidden-line drawing\n")
    md.append("`draw_bench`: `avis draw`'s exact hidden-line drawing (visible silhouettes, creases over 30 degrees, "
              "boundaries and intersection lines) at the fitted camera, %s, best of 3 after loading; the pieces are "
              "the lines cut at their visibility events, the strokes the visible pieces chained.\n" % dr["size"])
    md.append(about("draw.json", dr.get("machine")))
    rows = []
    for r in dr["runs"]:
        l = r["draw"]["lines"]
        rows.append([r["input"].split("/")[-1], r["facets"], "%.3f" % r["best_seconds"], "%.3f" % r["best_cpu_seconds"],
                     sum(l.values()), l["silhouette"], r["draw"]["pieces"], r["visible_strokes"],
                     "%.0f" % r["visible_length_px"], "%.0f" % r["peak_rss_mib"]])
    md.append(table(["input", "facets", "draw (s)", "CPU (s)", "lines", "silhouettes", "pieces", "visible strokes",
                     "visible length (px)", "peak RSS (MiB)"], rows))

history = ""
if os.path.exists(doc):
    text = open(doc).read()
    if MARK in text: history = text[text.index(MARK) + len(MARK):]
md.append(MARK + history if history else MARK + "\n")
open(doc, "w").write("\n".join(x.strip("\n") + "\n" for x in md))
print("benchmarks: wrote", doc)
EOF
