// Illumination of the classic course: I = Ka Ia Iobj + Kd sum <N,Lj> Iobj Ij + Ks sum <Rj,V>^n Ij,
// with flat (one intensity per facet), Gouraud (intensities interpolated) or Phong (normals
// interpolated) shading. Lighting is two-sided: a facet seen from its back is lit as if its
// normal faced the eye, decided once per facet.
#pragma once

#include "core/camera.hpp"
#include "core/project.hpp"
#include "core/scene.hpp"
#include "core/shadow.hpp"
#include "core/texture.hpp"

#include <cstdint>
#include <memory>
#include <vector>

namespace avis {

struct ProjectedScene;  // core/samples.hpp

enum class ShadingMode { flat, gouraud, phong };

// Intensity at a point with normal `n` (unit, facing the viewer) seen along `to_eye` (unit).
// `ambient` is Ia; point lights have no distance attenuation. Lights whose bit is set in
// `shadowed` (light j: bit j) add nothing: the point is in their shadow.
Vec3 illuminate(const std::vector<Light>& lights, const Vec3& ambient, const Material& m, const Vec3& p,
                const Vec3& n, const Vec3& to_eye, uint32_t shadowed = 0);
// The diffuse + specular term of one light at that point (what the light adds to the ambient).
Vec3 light_term(const Light& light, const Material& m, const Vec3& p, const Vec3& n, const Vec3& to_eye);

// The render context of one view: the scene, its camera, the shading mode, the lights and the
// shadows. Every algorithm projects and clips facets, interpolates their attributes and shades
// their samples through it, so that two algorithms that agree on a sample agree on its colour.
class RenderContext {
public:
    RenderContext(const Scene& scene, const Camera& cam, ShadingMode mode);

    // The facet's rings in clip space with their attributes (world position, normal facing the
    // eye, uv, and the Gouraud intensity when the mode is gouraud).
    std::vector<ClipRing> clip_rings(int facet) const;
    // The same for a piece of the facet (points on its plane, e.g. a BSP fragment): the
    // attributes at the piece's vertices are interpolated from the facet's vertices
    // (barycentric on triangles, mean value coordinates on polygons with holes).
    std::vector<ClipRing> clip_rings(int facet, const std::vector<Ring3>& piece) const;
    // Projects and clips facet `facet`: false when none of it is in the view volume.
    bool project(int facet, ScreenFacet& out) const;
    // The attributes of facet `facet` at the point of its plane seen at raster point (x, y):
    // the ray through (x, y) meets the plane at the world point, whose attributes are
    // interpolated as for clip_rings(facet, piece). For region shading (exact coverage).
    Attr attr_at(int facet, const Vec2& raster) const;
    // The colour of a sample of facet `facet` with interpolated attributes `a`, in the shadow of
    // the lights whose bits are set in `shadowed`. Flat and Phong drop those lights' terms
    // exactly. Gouraud interpolates one intensity for all lights: in the shadow of every light
    // the sample gets the ambient term exactly; in the shadow of some of them, their terms are
    // evaluated at the sample (position, interpolated normal) and subtracted, never going below
    // the ambient term.
    Vec3 color(int facet, const Attr& a, uint32_t shadowed = 0) const;
    // The same with the material's colour multiplied by `texel` (a texture's colour there). Flat
    // and Phong light the textured colour exactly; Gouraud multiplies its interpolated intensity
    // (the specular term included) by the texel.
    Vec3 color(int facet, const Attr& a, uint32_t shadowed, const Vec3& texel) const;
    // The colour of the sample of facet `facet` at raster point `at` (of this context's sample
    // grid) with attributes `a`: color() with the facet's texture filtered there (its footprint is
    // the sample's square; the exact filter averages the texture over that square). Every
    // sample-based algorithm shades through this.
    Vec3 shade(int facet, const Attr& a, const Vec2& at, uint32_t shadowed = 0) const;

    // Texture mapping (core/texture.hpp). The filter of textured facets (default mipmap).
    void set_texture_filter(TextureFilter f) { filter_ = f; }
    TextureFilter texture_filter() const { return filter_; }
    bool textured() const { return textured_; }  // some facet has a texture and uv
    // The facet's texture (null when its material has none or the facet has no uv) and the
    // projective map from raster points to its (u, v) (exact for uv affine on the facet's plane,
    // as on triangles: built from three well-spread vertices of the outer ring).
    const Texture* texture(int facet) const;
    const UvMap& uv_map(int facet) const;
    // The facet's texture colour at a sample at raster point `at` with texture coordinates `uv`.
    Vec3 texture_color(int facet, const Vec2& uv, const Vec2& at) const;
    // The same over an exact visible piece (raster ring `piece` in one pixel, `uv` at its
    // centroid `at`): exact integrates the texture over the piece, sat takes the box of the
    // piece's preimage, mipmap and ripmap take the pixel's footprint at the centroid.
    Vec3 texture_color(int facet, const Vec2& uv, const Vec2& at, const Ring2& piece) const;

    // The shadows the visibility algorithms and color() consult (none by default). Built for
    // this context's camera by shadowvol/ (RenderOptions::shadows).
    void set_shadows(ShadowsPtr s) { shadows_ = std::move(s); }
    const Shadows* shadows() const { return shadows_.get(); }

    // The rows [row_begin, row_end) of the sample grid asked for: the whole grid unless set.
    // render_samples sets bands of rows when supersampling without shadows; a renderer that
    // renders bands (the z-buffer) returns only those rows (SampleImage::row0 = row_begin), one
    // that does not ignores them and returns the whole grid.
    void set_rows(int begin, int end) { row_begin_ = begin, row_end_ = end; }
    // Exact producers built on the coverage accumulator keep, per region vertex, the line of its
    // outgoing edge (VisibleMap::lines) when this is set (for SVG output); off by default.
    void set_keep_edge_lines(bool on) { keep_lines_ = on; }
    bool keep_edge_lines() const { return keep_lines_; }
    int row_begin() const { return row_begin_; }
    int row_end() const { return row_end_ < 0 ? cam_.height : row_end_; }
    // The scene projected with this context's camera (project_scene, core/samples.hpp) in compact
    // mode: opaque triangles inside the view volume have empty rings and only their points in
    // ProjectedScene::tri (for the depth passes; project a facet again to shade it). Computed on
    // first use and kept while the context lives, so that a renderer called once per band of rows
    // projects once. Not thread-safe: call it from one thread at a time.
    const ProjectedScene& projected() const;

    const Scene& scene() const { return scene_; }
    const Camera& camera() const { return cam_; }
    ShadingMode mode() const { return mode_; }
    const std::vector<Light>& lights() const { return lights_; }

    // The facet's material (the default one for an index out of range).
    const Material& material(int facet) const;
    // Attributes of facet `facet` at a point `x` of its plane (see clip_rings(facet, piece)).
    Attr interpolate(int facet, const Vec3& x) const;

private:
    Attr vertex_attr(int facet, size_t ring, size_t i) const;

    const Scene& scene_;
    const Camera& cam_;
    ShadingMode mode_;
    std::vector<Light> lights_;      // the scene's, or a headlight
    std::vector<double> side_;       // +1 front face towards the eye, -1 back face
    std::vector<Vec3> normal_;       // geometric unit normal per facet
    std::vector<Vec3> flat_;         // flat intensity per facet (flat mode)
    std::vector<Vec3> flat_at_;      // the point it is evaluated at (the outer ring's vertex mean)
    ShadowsPtr shadows_;
    TextureFilter filter_ = TextureFilter::mipmap;
    bool textured_ = false;
    std::vector<UvMap> uvmap_;       // per facet; valid only on textured facets
    Mat4 inv_viewproj_{1.0};
    int row_begin_ = 0, row_end_ = -1;
    bool keep_lines_ = false;
    mutable std::shared_ptr<const ProjectedScene> projected_;
};

// The geometric unit normal of a facet (Newell's, of its outer ring); 0 for a zero-area facet.
Vec3 facet_normal(const Facet& f);

// Fills Facet::normals where a facet has none: the average of the unit normals of the facets
// that share the vertex position (area-independent, as in the course).
void compute_vertex_normals(Scene& scene);

}  // namespace avis
