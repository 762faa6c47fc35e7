// Texture mapping: images in linear RGB addressed by (u, v) in [0, 1]^2 (v = 0 at the image's
// bottom row, the OBJ convention), wrapped (repeat) or clamped, and the filters that give a
// sample its texture colour from the tangent linear map of the inverse mapping (x, y) -> (u, v):
//   none      the nearest texel;
//   bilinear  bilinear interpolation of the four nearest texels;
//   mipmap    Williams 1983: the pyramid of 2x2 means, level log2(C) with C = max(Cu, Cv),
//             Cu = sqrt(f'x^2 + g'x^2), Cv = sqrt(f'y^2 + g'y^2) (f, g: u, v in texels of level
//             0), bilinear in the two levels around it and linear between them;
//   ripmap    Gangnet, Perny and Coueignoux 1984: the textures T(p, q) reduced p times along u and
//             q times along v (2x1 and 1x2 means), p = log2 of the footprint's extent along u,
//             max(|f'x|, |f'y|), q likewise along v, bilinear in each of the four textures
//             around (p, q) and bilinear between them;
//   sat       Crow 1984: the summed-area table, the exact mean of the texels (as constant
//             squares) over the bounding rectangle of the footprint parallelogram (at least one
//             texel wide);
//   exact     the reference: the mean of the nearest-texel texture over the sample's square (or
//             an exact visible piece) in screen space, computed exactly by cutting the square at
//             the images of the texel boundaries (lines, since the inverse mapping is projective).
// The pyramids need power-of-two sides: a texture of other sides is resampled once (bilinear) to
// the next powers of two for mipmap and ripmap only; the other filters use it as it is.
// Levels are numbered by reduction: level k has sides 2^-k of level 0 (the course's p = n - k).
#pragma once

#include "core/error.hpp"
#include "core/geometry.hpp"

#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace avis {

enum class TextureFilter { none, bilinear, mipmap, ripmap, sat, exact };
enum class TextureWrap { repeat, clamp };

Result<TextureFilter> parse_texture_filter(const std::string& s);
const char* texture_filter_name(TextureFilter f);

// d(u, v)/d(x, y): du_dx = f'x, du_dy = f'y, dv_dx = g'x, dv_dy = g'y, in uv units per pixel.
struct UvJacobian {
    double du_dx = 0, du_dy = 0, dv_dx = 0, dv_dy = 0;
};

// The projective map from raster (x, y) to (u, v) on a plane: (U, V, Q) = M (x, y, 1), u = U / Q,
// v = V / Q (rows of M: m[0], m[1], m[2]). Q > 0 on the side of the eye's view.
struct UvMap {
    Vec3 m[3] = {Vec3(0), Vec3(0), Vec3(0)};
    bool valid = false;  // false: the uv are degenerate on the facet (no footprint)

    double q(const Vec2& p) const { return glm::dot(m[2], Vec3(p, 1.0)); }
    Vec2 uv(const Vec2& p) const;
    UvJacobian jacobian(const Vec2& p) const;
};

class Texture {
public:
    // `texels`: w * h linear RGB values, row 0 at v = 0 (the image's bottom row).
    Texture(std::string name, int w, int h, std::vector<Vec3> texels, TextureWrap wrap = TextureWrap::repeat);

    const std::string& name() const { return name_; }
    int width() const { return base_.w; }
    int height() const { return base_.h; }
    TextureWrap wrap() const { return wrap_; }
    // Texel (i, j) with i, j wrapped or clamped; column i covers u in [i/w, (i+1)/w).
    const Vec3& texel(long long i, long long j) const { return base_.at(i, j, wrap_); }

    Vec3 nearest(const Vec2& uv) const { return base_.nearest(uv, wrap_); }
    Vec3 bilinear(const Vec2& uv) const { return base_.bilinear(uv, wrap_); }
    // The filtered colour at uv with footprint J (filters none .. sat; exact needs the sample's
    // square: exact_mean).
    Vec3 sample(TextureFilter f, const Vec2& uv, const UvJacobian& J) const;

    // Williams: the continuous level log2(C) clamped to [0, mip_levels() - 1].
    double mip_level(const UvJacobian& J) const;
    Vec3 mipmap(const Vec2& uv, const UvJacobian& J) const;
    // Gangnet: the continuous levels (p, q) along u and v, clamped to the ripmap's range.
    Vec2 rip_levels(const UvJacobian& J) const;
    Vec3 ripmap(const Vec2& uv, const UvJacobian& J) const;
    // Crow: the mean over the texel rectangle [s0, s1] x [t0, t1] (texel units of level 0).
    Vec3 box_mean(double s0, double s1, double t0, double t1) const;
    Vec3 sat(const Vec2& uv, const UvJacobian& J) const;
    // The exact mean of the nearest-texel texture over the convex raster polygon `poly` (on the
    // side Q > 0 of `map`), weighted by raster area. Empty or degenerate: the texel at its first vertex.
    Vec3 exact_mean(const UvMap& map, const std::vector<Vec2>& poly) const;

    int mip_levels() const;                   // levels of the pyramid (1 + log2 of its larger side)
    int level_width(int k) const;             // sides of mip level k
    int level_height(int k) const;
    Vec3 mip_bilinear(int k, const Vec2& uv) const;  // bilinear in mip level k
    // Memory of each prefiltered structure, in bytes (built on first use, once).
    size_t mip_bytes() const;
    size_t rip_bytes() const;
    size_t sat_bytes() const;

private:
    struct Level {
        int w = 0, h = 0;
        std::vector<Vec3> t;
        const Vec3& at(long long i, long long j, TextureWrap wrap) const;
        Vec3 nearest(const Vec2& uv, TextureWrap wrap) const;
        Vec3 bilinear(const Vec2& uv, TextureWrap wrap) const;
    };
    const std::vector<Level>& mip() const;
    const std::vector<Level>& rip() const;  // (p, q) at p * rip_q_ + q
    const std::vector<Vec3>& sat_table() const;
    Vec3 sat_integral(double s, double t) const;  // integral of the texture over [0, s] x [0, t]
    Level pow2() const;

    std::string name_;
    Level base_;
    TextureWrap wrap_;
    int log_w_ = 0, log_h_ = 0;  // the powers of two of the pyramids' level 0
    mutable std::once_flag mip_once_, rip_once_, sat_once_;
    mutable std::vector<Level> mip_, rip_;
    mutable std::vector<Vec3> sat_;  // (w + 1) x (h + 1) prefix sums, in doubles
};

using TexturePtr = std::shared_ptr<const Texture>;

}  // namespace avis
