// The two-pass z-buffer of the course ("Méthode appliquant deux fois un algorithme de parties
// cachées de type Z-Buffer"; Williams 1978, "Casting curved shadows on curved surfaces"): a depth
// image of the scene seen from each light (Z_Buffer_Ecl), then, for the point (X, Y, Z) seen at a
// sample, its coordinates (Xl, Yl, Zl) in the light's frame and its texel (xl, yl): shadowed when
// Zl > Z_Buffer_Ecl[xl][yl] + bias.
//
// The light's frame is aimed at B, the barycentre of the 8 corners of the view pyramid, and framed
// around those corners (so every segment from the light to a visible point is inside the light's
// view). A point light inside or beside the pyramid (a corner not strictly in front of it, or a
// half-angle beyond 60 degrees) uses a cube map instead: six 90-degree views. A directional light
// gets a parallel view along its direction, framed around the corners and deep enough to hold
// every facet on the light's side. Depths are compared as distances along the view axis; the
// tolerance is `ShadowOptions::bias` times the view's depth range (far - near), plus a slope term
// when the surface's normal is known: how far in depth the surface's plane moves within one texel
// of the light's view (at most kMaxSlope texels' width), so that a lit plane does not shadow itself
// between texel centres ("shadow acne").
#pragma once

#include "core/shading.hpp"
#include "core/shadow.hpp"

#include <vector>

namespace avis::shadow {

class ShadowMap final : public Shadows {
public:
    // Renders the depth images of every light of ctx.lights() (opaque and transparent facets
    // all cast) at opt.map_size texels per side. The render context must outlive this object.
    ShadowMap(const RenderContext& ctx, const ShadowOptions& opt, Stats& stats, int threads = 0);

    ShadowMethod method() const override { return ShadowMethod::map; }
    void classify(const RenderContext& ctx, const ProjectedScene& proj, const std::vector<int>& winner,
                  const std::vector<double>& depth, std::vector<uint32_t>& mask, Stats& stats,
                  int threads) const override;
    // Each opaque region takes the test at the world point seen at its centroid (the map has no
    // exact boundaries to cut regions at).
    VisibleMap split(const VisibleMap& map, const RenderContext& ctx, Stats& stats, int threads = 0) const override;
    const std::vector<ShadowPolygon>& polygons() const override { return none_; }
    int start_count(int, double, double) const override { return 0; }

    // True when world point p is in the shadow of light `light` by the map's test; `normal` (unit,
    // or null: no slope term) is the geometric normal of the surface p lies on.
    bool shadowed(int light, const Vec3& p, const Vec3* normal = nullptr) const;
    static constexpr double kMaxSlope = 10;

    struct View {
        Camera cam;                 // the light's view: viewproj, width = height = map size
        bool parallel = false;
        std::vector<double> depth;  // nearest ndc z per texel (+inf: nothing)
    };
    const std::vector<std::vector<View>>& views() const { return views_; }

private:
    double linear(const View& v, double ndc_z) const;

    const Camera& cam_;
    double bias_;
    std::vector<std::vector<View>> views_;  // per light: one view, or six (cube map)
    std::vector<Vec3> light_pos_;
    std::vector<Vec3> normal_;  // per facet, unit (facet_normal)
    std::vector<ShadowPolygon> none_;
};

}  // namespace avis::shadow
