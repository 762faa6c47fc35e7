// The shadow-volume counter for sample-based algorithms (course: "OMBRES PORTEES", volumes d'ombre,
// the counter C): C = C0 (volumes containing the start of the ray) + the signs of the shadow
// polygons strictly in front of the visible point (+1 "PO visible", -1 "PO non visible");
// the point is in the shadow when C > 0.
#pragma once

#include "core/shading.hpp"
#include "core/shadow.hpp"
#include "shadowvol/volumes.hpp"

#include <vector>

namespace avis::shadow {

class VolumeShadows final : public Shadows {
public:
    // Builds the volumes of ctx.lights() for ctx.camera() and projects their polygons on its
    // raster. The render context (its scene and camera) must outlive this object.
    VolumeShadows(const RenderContext& ctx, Stats& stats);

    ShadowMethod method() const override { return ShadowMethod::volume; }
    void classify(const RenderContext& ctx, const ProjectedScene& proj, const std::vector<int>& winner,
                  const std::vector<double>& depth, std::vector<uint32_t>& mask, Stats& stats,
                  int threads) const override;
    VisibleMap split(const VisibleMap& map, const RenderContext& ctx, Stats& stats, int threads = 0) const override;
    const std::vector<ShadowPolygon>& polygons() const override { return vol_.polygons; }
    int start_count(int light, double x, double y) const override;

    // The counter C of light `light` at every sample (0 where winner[k] < 0): what classify()
    // thresholds. Rasterizes every polygon of the light with core's clip/project/fill and adds its
    // sign where it is strictly in front of the visible depth, except on its own caster facet.
    std::vector<int> counts(int light, const std::vector<int>& winner, const std::vector<double>& depth,
                            int threads) const;

    // The counter's terms at every sample for light `light` (--shadow-counts): C0 (start_count,
    // at every sample), and the light's polygons filled at the sample, as counts(): strictly in
    // front of the visible point facing the eye (sign +1) and facing away (-1), the terms counts()
    // adds; strictly behind it (hidden by the visible surface). Polygons cast by the visible facet
    // itself and those at its depth are in none. Where no facet is visible only c0 is set (front,
    // back and hidden are 0). C0 + front - back is counts() where a facet is visible.
    struct CountLayers {
        std::vector<int> c0, front, back, hidden;
    };
    CountLayers count_layers(int light, const std::vector<int>& winner, const std::vector<double>& depth, int threads) const;

    // The counter at world point p, exactly, without rasterizing: the sum over the light's volumes
    // of the caps crossed by the segment p -> light (a point on a boundary is not inside). What
    // counts() gives at a visible point p away from exact ties.
    int count_at(int light, const Vec3& p) const;

    const ShadowVolumes& volumes() const { return vol_; }

private:
    // The counter's row loop, shared by counts() and count_layers(): for every row band, start(s,
    // c0) at every sample s (c0() computes its C0), then hit(poly, s, z) at every sample s that a
    // shadow polygon of `light` covers, z its depth there.
    template <class Start, class Hit>
    void count_rows(int light, int threads, Start&& start, Hit&& hit) const;
    const Camera& cam_;
    const Scene& scene_;
    ShadowVolumes vol_;
    std::vector<ScreenFacet> screen_;  // per polygon, projected (empty rings: outside the view)
    std::vector<int> ylo_, yhi_;

    // start_count()'s filter: per light, the near caps of its per-pixel volumes with a raster box
    // holding every raster point whose near point the cap's cone (the points whose segment to the
    // light crosses the cap) may contain; caps whose box could not be bounded are in `always`.
    struct NearCap {
        int volume, cap;
        double x0, y0, x1, y1;
    };
    struct NearGrid {
        std::vector<NearCap> caps;
        std::vector<int> always;                // indexes caps, tested at every point
        std::vector<std::vector<int>> tiles;    // per kNearTile x kNearTile raster tile, indexes caps
        int tx = 0, ty = 0;
    };
    static constexpr int kNearTile = 8;
    std::vector<NearGrid> near_;
    void build_near_grid();
};

}  // namespace avis::shadow
