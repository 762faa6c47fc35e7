// libFuzzer target: the whole render of a tiny scene. The bytes are an OFF file; its facets are
// rendered at 16x16 from a fitted camera (and from a camera inside the scene) with the z-buffer,
// the ray caster, the scanline (both modes), the BSP painter, the depth sort and Warnock's
// subdivision. Every id must be -1 or a facet id; and as the scanline, the BSP, the depth sort and
// Warnock share core's fill with the z-buffer, their ids must equal the z-buffer's except at exact
// depth ties (core/depth_tie.hpp) - a broken promise traps.
#include "fuzz_common.hpp"

#include "core/depth_tie.hpp"
#include "core/raycast.hpp"
#include "core/samples.hpp"
#include "core/zbuffer.hpp"
#include "bsp/bsp.hpp"
#include "bsp/depthsort.hpp"
#include "scanline/scanline.hpp"
#include "warnock/warnock.hpp"

#include <cstdlib>

namespace {

using namespace avis;

void check_ids(const SampleImage& img, const Scene& sc) {
    for (int id : img.id) avis::fuzz::require(id >= -1 && id <= sc.max_id());
}

// The promise of the shared fill: equal to the z-buffer but at exact ties.
void check_against(const SampleImage& ref, const SampleImage& img, const DepthTieRule& rule) {
    for (int y = 0; y < ref.height; ++y)
        for (int x = 0; x < ref.width; ++x) {
            const size_t k = size_t(y) * ref.width + x;
            if (ref.id[k] != img.id[k]) avis::fuzz::require(rule.classify(x, y, ref.id[k], img.id[k]).tie());
        }
}

void render_all(const Scene& sc, const CameraSpec& spec) {
    auto cam = make_camera(spec, sc.bounds());
    if (!cam) return;
    const RenderContext sh(sc, *cam, ShadingMode::phong);
    Stats st;
    const SampleImage zb = render_zbuffer(sh, st, 1);
    check_ids(zb, sc);
    check_ids(render_raycast(sh, st, 1), sc);
    const ProjectedScene proj = project_scene(sh);
    const DepthTieRule rule(sc, proj);
    // Set AVIS_FUZZ_IDS=0 to look for crashes only.
    static const bool compare = !std::getenv("AVIS_FUZZ_IDS") || std::string(std::getenv("AVIS_FUZZ_IDS")) != "0";
    for (ScanlineMode m : {ScanlineMode::span, ScanlineMode::zbuf}) {
        const SampleImage s = render_scanline(sh, st, m, 1);
        check_ids(s, sc);
        if (compare) check_against(zb, s, rule);
    }
    auto tree = build_bsp(sc);
    if (tree) {
        const SampleImage b = render_bsp(*tree, sh, st, 1);
        check_ids(b, sc);
        if (compare) check_against(zb, b, rule);
    }
    auto ds = prepare_depthsort(sc);
    if (ds) {
        const SampleImage d = render_depthsort(*ds, sh, st, 1);
        check_ids(d, sc);
        if (compare) check_against(zb, d, rule);
    }
    const SampleImage w = render_warnock(sh, st, 1);
    check_ids(w, sc);
    if (compare) check_against(zb, w, rule);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size > 4096) return 0;
    auto soup = parse_off("fuzz.off", avis::fuzz::bytes(data, size));
    if (!soup || soup->faces.size() > 64) return 0;
    Scene sc;
    add_soup(sc, *soup, 0, 0, 0, Mat4(1.0));
    const Bounds b = sc.bounds();
    if (b.empty()) return 0;
    render_all(sc, fit_camera(b, 16, 16, 40, false));
    render_all(sc, fit_camera(b, 16, 16, 40, true));
    CameraSpec inside;  // the eye at the centre of the scene: facets cross the eye plane
    inside.eye = b.center();
    inside.target = b.center() + Vec3(0.3, -0.2, -1.0) * std::max(1e-300, glm::length(b.size()));
    inside.width = inside.height = 16;
    render_all(sc, inside);
    return 0;
}
