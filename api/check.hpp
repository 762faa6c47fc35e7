// `avis check` as every front end runs it (the avis command, the Python module's avis.check):
// renders the input at the pinned camera with every sample algorithm at one sample per pixel (an
// exact producer without a sample renderer, tiles: its VisibleMap at the pixel centres), compares
// the ids with the z-buffer's (the reference) sample by sample, and sorts each disagreement into an
// exact depth tie or a real disagreement by the exact rule of core/depth_tie.hpp. Then compares the
// exact producers' VisibleMaps (--aa exact): per pixel, the visible area of every facet (and of
// every transparent layer) must agree within 1e-9 px^2 with the first producer's. With shadows
// (--shadows, volume by default when shadowvol/ is built), every algorithm's per-sample shadow mask
// of the first light must equal the z-buffer's wherever both see the same facet, and the exact
// producers' shadowed area per pixel and facet must agree within 1e-9 px^2.
#pragma once

#include "api/algorithms.hpp"
#include "api/camera_args.hpp"

#include "core/depth_tie.hpp"
#include "core/error.hpp"
#include "core/scene.hpp"
#include "core/shadow.hpp"
#include "core/stats.hpp"

#include <string>
#include <vector>

namespace avis::api {

// The flags of `avis check` that decide what is compared (the camera flags included), as given.
struct CheckSettings : CameraArgs {
    std::string algos;    // comma-separated subset of algorithm_names(); empty: all
    int threads = 0;
    bool no_exact = false;  // skip the exact coverage comparison
    std::string shadows;    // none | volume | map; empty: volume when this build has shadows
    std::vector<std::string> lights;  // --light X,Y,Z[,I]: replace the scene's lights
    AlgoOptions algo_options;
};

// The settings checked.
struct CheckPlan {
    CheckSettings settings;
    CameraFlags camera;
    std::vector<std::string> algos;  // compared with the z-buffer (the z-buffer itself not listed)
    ShadowOptions shadow;
    bool shadows_asked = false;      // --shadows given (else the default, skipped when not built)
    std::vector<Light> lights;
};
Result<CheckPlan> plan_check(const CheckSettings& s);

struct Disagreement {
    int x, y, ref_id, id;
    SampleTruth truth;
};

struct ShadowDisagreement {
    int x, y, id;
    bool ref_shadowed;  // the z-buffer's mask; the algorithm's is the opposite
};

struct AlgoResult {
    std::string name;
    double seconds = 0;
    std::string error;  // the algorithm could not run (prepare failed)
    bool exact_only = false;  // no sample renderer: its samples are its exact map's pixel centres
    size_t ties = 0, real = 0;
    std::vector<Disagreement> list;  // the first kListed
    size_t shadow_differing = 0;     // samples with the z-buffer's id whose shadow mask differs
    std::vector<ShadowDisagreement> shadow_list;
};

struct CoverageDiff {
    int x, y, id;
    bool layer, shadow;
    double a, b;
};

struct CoverageResult {
    std::string name;  // the producer compared with the first one
    double seconds = 0;
    size_t differing = 0;  // (pixel, facet) pairs beyond the tolerance
    double max_diff = 0;
    std::vector<CoverageDiff> list;
};

constexpr double kCoverageTolerance = 1e-9;  // per pixel and facet, in pixels (px^2)

// The shadow methods against each other (with --shadows volume or object, and an exact producer):
// the exact map of the tiles producer split by the counter's polygons and by the object-space
// fragments, shadowed area per pixel, facet and light compared to kCoverageTolerance (a failure
// beyond it); and the z-buffer's light-0 mask per sample with the counter, the fragments and the
// shadow map (counted, not a failure: they differ on boundaries and the map by its resolution).
struct ShadowMethodsResult {
    bool ran = false;
    size_t area_differing = 0;  // (pixel, facet, light) beyond the tolerance
    double area_max_diff = 0;
    std::vector<CoverageDiff> list;
    size_t samples_volume_vs_object = 0, samples_map_vs_object = 0;
    double seconds = 0;
};

// What a check found.
struct CheckReport {
    CameraSpec spec;
    int width = 0, height = 0;  // the samples
    size_t facets = 0;
    bool shadows = false;           // shadows were compared
    ShadowMethod shadow_method = ShadowMethod::none;
    Stats shadow_stats;
    AlgoResult reference;           // the z-buffer
    std::vector<AlgoResult> results;
    std::string exact_reference;    // the first exact producer, the others are compared with it
    double exact_reference_seconds = 0;
    std::vector<CoverageResult> coverage;
    ShadowMethodsResult shadow_methods;
    bool has_exact = false;
    // With textures: the samples whose z-buffer id differs between the scene and the scene with
    // its textures removed (textures change colours only: 0); -1 when the scene has none.
    long long texture_id_differences = -1;
    bool pass() const;
};

// Runs the check on `scene` (the plan's lights already given to it); `input` names the file in
// errors (empty: the demo scene or arrays).
Result<CheckReport> run_check(const CheckPlan& plan, const Scene& scene, const std::string& input);
// The report as `avis check --json` writes it.
Stats check_json(const CheckReport& r, const std::string& input);

}  // namespace avis::api
