// The course's illumination model ("modèles d'éclairement"): ambient + Lambert diffuse + Phong
// specular, summed over the lights; flat, Gouraud (1971) and Phong (1975) shading. Attributes at
// points inside a polygon come from barycentric coordinates on triangles and from mean value
// coordinates on other polygons (Hormann & Floater 2006, "Mean value coordinates for arbitrary
// planar polygons", which also covers holes), both exact for attributes that are affine on the
// facet's plane, such as the world position.
#include "core/shading.hpp"

#include <glm/gtc/matrix_inverse.hpp>

#include <cmath>
#include <unordered_map>

namespace avis {

Vec3 facet_normal(const Facet& f) {
    if (f.rings.empty()) return Vec3(0);
    const Vec3 n = newell_normal(f.rings[0]);
    const double l = glm::length(n);
    return l > 0 ? n / l : Vec3(0);
}

Vec3 light_term(const Light& L, const Material& m, const Vec3& p, const Vec3& n, const Vec3& to_eye) {
    Vec3 l = L.kind == Light::Kind::point ? L.position - p : L.position;
    const double ll = glm::length(l);
    if (!(ll > 0)) return Vec3(0);
    l /= ll;
    const double nl = glm::dot(n, l);
    if (nl <= 0) return Vec3(0);
    Vec3 I = m.kd * nl * m.color * L.intensity;
    const Vec3 r = 2.0 * nl * n - l;
    const double rv = glm::dot(r, to_eye);
    if (rv > 0 && m.ks > 0) I += m.ks * std::pow(rv, m.n) * L.intensity;
    return I;
}

Vec3 illuminate(const std::vector<Light>& lights, const Vec3& ambient, const Material& m, const Vec3& p,
                const Vec3& n, const Vec3& to_eye, uint32_t shadowed) {
    Vec3 I = m.ka * ambient * m.color;
    for (size_t j = 0; j < lights.size(); ++j)
        if (j >= 32 || !(shadowed >> j & 1u)) I += light_term(lights[j], m, p, n, to_eye);
    return I;
}

namespace {

// Drops the dominant axis of `n`: a 2D frame on the facet's plane in which it does not degenerate.
int dominant_axis(const Vec3& n) {
    const Vec3 a = glm::abs(n);
    return a.x >= a.y && a.x >= a.z ? 0 : (a.y >= a.z ? 1 : 2);
}
Vec2 drop(const Vec3& p, int axis) { return axis == 0 ? Vec2(p.y, p.z) : axis == 1 ? Vec2(p.z, p.x) : Vec2(p.x, p.y); }

// The projective map raster -> (u, v) of a facet with uv: the affine uv of its plane through three
// well-spread vertices of the outer ring (the first, the farthest from it, the farthest from their
// line), composed with the inverse of the plane's projection to homogeneous raster coordinates.
UvMap facet_uv_map(const Facet& f, const Camera& cam) {
    UvMap m;
    if (f.rings.empty() || f.uvs.empty() || f.rings[0].size() < 3) return m;
    const Ring3& r = f.rings[0];
    size_t b = 0, c = 0;
    double db = 0, dc = 0;
    for (size_t i = 1; i < r.size(); ++i)
        if (const double d = glm::length(r[i] - r[0]); d > db) db = d, b = i;
    for (size_t i = 1; i < r.size(); ++i)
        if (const double d = glm::length(glm::cross(r[b] - r[0], r[i] - r[0])); d > dc) dc = d, c = i;
    if (b == 0 || c == 0 || b == c) return m;
    // Clip-space images of the plane's frame (E1, E2 directions, P0 point), then homogeneous raster.
    auto raster_h = [&](const Vec4& k) {
        return Vec3((k.x + k.w) * 0.5 * cam.width, (k.w - k.y) * 0.5 * cam.height, k.w);
    };
    const glm::dmat3 R(raster_h(cam.viewproj * Vec4(r[b] - r[0], 0.0)), raster_h(cam.viewproj * Vec4(r[c] - r[0], 0.0)),
                       raster_h(cam.viewproj * Vec4(r[0], 1.0)));
    if (!(std::abs(glm::determinant(R)) > 0)) return m;
    const std::vector<Vec2>& uv = f.uvs[0];
    const glm::dmat3 A(Vec3(uv[b] - uv[0], 0.0), Vec3(uv[c] - uv[0], 0.0), Vec3(uv[0], 1.0));
    const glm::dmat3 M = A * glm::inverse(R);
    for (int i = 0; i < 3; ++i) m.m[i] = Vec3(M[0][i], M[1][i], M[2][i]);
    m.valid = std::isfinite(M[0][0] + M[1][1] + M[2][2] + M[0][2] + M[1][2] + M[2][0] + M[2][1] + M[0][1] + M[1][0]);
    return m;
}

// The square of side 1 around a sample, clipped to where the plane's Q is at least a sixteenth of
// its value at the sample: near the vanishing line the square's preimage would be unbounded.
Ring2 sample_square(const UvMap& map, const Vec2& at) {
    Ring2 sq{at + Vec2(-0.5, -0.5), at + Vec2(0.5, -0.5), at + Vec2(0.5, 0.5), at + Vec2(-0.5, 0.5)};
    const double qmin = map.q(at) / 16;
    Ring2 out;
    for (size_t i = 0; i < 4; ++i) {
        const Vec2& a = sq[i];
        const Vec2& b = sq[(i + 1) % 4];
        const double la = map.q(a) - qmin, lb = map.q(b) - qmin;
        if (la >= 0) out.push_back(a);
        if ((la >= 0) != (lb >= 0)) out.push_back(a + (b - a) * (la / (la - lb)));
    }
    return out;
}


}  // namespace

RenderContext::RenderContext(const Scene& scene, const Camera& cam, ShadingMode mode) : scene_(scene), cam_(cam), mode_(mode) {
    lights_ = scene.lights;
    if (lights_.empty()) {  // a headlight, so that an unlit mesh is still readable
        Light h;
        h.kind = cam.ortho() ? Light::Kind::directional : Light::Kind::point;
        h.position = cam.ortho() ? cam.to_eye(Vec3(0)) : cam.eye;
        lights_.push_back(h);
    }
    inv_viewproj_ = glm::inverse(cam.viewproj);
    const size_t n = scene.facets.size();
    side_.resize(n);
    normal_.resize(n);
    if (mode == ShadingMode::flat) {
        flat_.resize(n);
        flat_at_.resize(n);
    }
    if (!scene.textures.empty()) uvmap_.resize(n);  // untextured scenes pay nothing
    for (size_t i = 0; i < n; ++i) {
        const Facet& f = scene.facets[i];
        if (!uvmap_.empty() && texture(int(i))) {
            uvmap_[i] = facet_uv_map(f, cam);
            textured_ = true;
        }
        normal_[i] = facet_normal(f);
        const Vec3& p0 = f.rings.empty() || f.rings[0].empty() ? Vec3(0) : f.rings[0][0];
        side_[i] = glm::dot(normal_[i], cam.to_eye(p0)) >= 0 ? 1.0 : -1.0;
        if (mode == ShadingMode::flat) {
            Vec3 c(0);
            for (const Vec3& p : f.rings.empty() ? Ring3{} : f.rings[0]) c += p;
            if (!f.rings.empty() && !f.rings[0].empty()) c /= double(f.rings[0].size());
            flat_at_[i] = c;
            flat_[i] = illuminate(lights_, scene.ambient, material(i), c, normal_[i] * side_[i], cam.to_eye(c));
        }
    }
}

const Material& RenderContext::material(int facet) const {
    const int m = scene_.facets[facet].material;
    return scene_.materials[m >= 0 && size_t(m) < scene_.materials.size() ? m : 0];
}

const Texture* RenderContext::texture(int facet) const {
    const Facet& f = scene_.facets[size_t(facet)];
    const int t = material(facet).texture;
    if (f.uvs.empty() || t < 0 || size_t(t) >= scene_.textures.size()) return nullptr;
    return scene_.textures[size_t(t)].get();
}

const UvMap& RenderContext::uv_map(int facet) const {
    static const UvMap none;
    return size_t(facet) < uvmap_.size() ? uvmap_[size_t(facet)] : none;
}

Vec3 RenderContext::texture_color(int facet, const Vec2& uv, const Vec2& at) const {
    const Texture* t = texture(facet);
    if (!t) return Vec3(1);
    const UvMap& m = uvmap_[size_t(facet)];
    if (filter_ == TextureFilter::exact) return m.valid ? t->exact_mean(m, sample_square(m, at)) : t->nearest(uv);
    return t->sample(filter_, uv, m.jacobian(at));
}

Vec3 RenderContext::texture_color(int facet, const Vec2& uv, const Vec2& at, const Ring2& piece) const {
    const Texture* t = texture(facet);
    if (!t) return Vec3(1);
    const UvMap& m = uvmap_[size_t(facet)];
    if (!m.valid || piece.size() < 3) return t->sample(filter_, uv, {});
    if (filter_ == TextureFilter::exact) return t->exact_mean(m, piece);
    if (filter_ == TextureFilter::sat) {
        Vec2 lo(INFINITY), hi(-INFINITY);
        for (const Vec2& p : piece) {
            const Vec2 q = m.uv(p);
            lo = glm::min(lo, q), hi = glm::max(hi, q);
        }
        const double w = t->width(), h = t->height();
        const double cs = (lo.x + hi.x) * 0.5 * w, ct = (lo.y + hi.y) * 0.5 * h;
        const double hs = std::max(0.5, (hi.x - lo.x) * 0.5 * w), ht = std::max(0.5, (hi.y - lo.y) * 0.5 * h);
        return t->box_mean(cs - hs, cs + hs, ct - ht, ct + ht);
    }
    return t->sample(filter_, uv, m.jacobian(at));
}

Vec3 RenderContext::shade(int facet, const Attr& a, const Vec2& at, uint32_t shadowed) const {
    if (!textured_ || !texture(facet)) return color(facet, a, shadowed);
    return color(facet, a, shadowed, texture_color(facet, a.uv, at));
}

Attr RenderContext::vertex_attr(int facet, size_t ring, size_t i) const {
    const Facet& f = scene_.facets[facet];
    Attr a;
    a.world = f.rings[ring][i];
    Vec3 n = normal_[facet];
    if (!f.normals.empty()) {
        const Vec3 vn = f.normals[ring][i];
        const double l = glm::length(vn);
        if (l > 0) n = glm::dot(vn, normal_[facet]) < 0 ? -vn / l : vn / l;  // agree with the facet's orientation
    }
    a.normal = n * side_[facet];
    if (!f.uvs.empty()) a.uv = f.uvs[ring][i];
    if (mode_ == ShadingMode::gouraud) a.color = illuminate(lights_, scene_.ambient, material(facet), a.world, a.normal, cam_.to_eye(a.world));
    return a;
}

std::vector<ClipRing> RenderContext::clip_rings(int facet) const {
    const Facet& f = scene_.facets[facet];
    std::vector<ClipRing> out(f.rings.size());
    for (size_t r = 0; r < f.rings.size(); ++r) {
        out[r].resize(f.rings[r].size());
        for (size_t i = 0; i < f.rings[r].size(); ++i) out[r][i] = {cam_.clip(f.rings[r][i]), vertex_attr(facet, r, i)};
    }
    return out;
}

Attr RenderContext::interpolate(int facet, const Vec3& x) const {
    const Facet& f = scene_.facets[facet];
    const int axis = dominant_axis(normal_[facet] == Vec3(0) ? Vec3(0, 0, 1) : normal_[facet]);
    const Vec2 p = drop(x, axis);
    // Triangles: barycentric coordinates.
    if (f.rings.size() == 1 && f.rings[0].size() == 3) {
        const Vec2 a = drop(f.rings[0][0], axis), b = drop(f.rings[0][1], axis), c = drop(f.rings[0][2], axis);
        const double d = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
        if (d != 0) {
            const double u = ((b.x - p.x) * (c.y - p.y) - (c.x - p.x) * (b.y - p.y)) / d;
            const double v = ((c.x - p.x) * (a.y - p.y) - (a.x - p.x) * (c.y - p.y)) / d;
            Attr r = vertex_attr(facet, 0, 0) * u + vertex_attr(facet, 0, 1) * v + vertex_attr(facet, 0, 2) * (1 - u - v);
            r.world = x;
            return r;
        }
    }
    // Mean value coordinates over all rings (Hormann & Floater 2006, Proposition 4.2).
    Attr sum;
    double wsum = 0;
    for (size_t ri = 0; ri < f.rings.size(); ++ri) {
        const Ring3& ring = f.rings[ri];
        const size_t n = ring.size();
        if (n < 2) continue;
        std::vector<Vec2> s(n);
        std::vector<double> r(n), t(n);
        for (size_t i = 0; i < n; ++i) {
            s[i] = drop(ring[i], axis) - p;
            r[i] = glm::length(s[i]);
            if (r[i] == 0) {
                Attr a = vertex_attr(facet, ri, i);
                a.world = x;
                return a;
            }
        }
        for (size_t i = 0; i < n; ++i) {
            const size_t j = (i + 1) % n;
            const double A = s[i].x * s[j].y - s[j].x * s[i].y;
            const double D = glm::dot(s[i], s[j]);
            if (A == 0 && D < 0) {  // on the edge (i, j): linear along it
                Attr a = vertex_attr(facet, ri, i) * (r[j] / (r[i] + r[j])) + vertex_attr(facet, ri, j) * (r[i] / (r[i] + r[j]));
                a.world = x;
                return a;
            }
            t[i] = A != 0 ? (r[i] * r[j] - D) / A : 0.0;
        }
        for (size_t i = 0; i < n; ++i) {
            const double w = (t[(i + n - 1) % n] + t[i]) / r[i];
            sum += vertex_attr(facet, ri, i) * w;
            wsum += w;
        }
    }
    Attr a = wsum != 0 ? sum * (1.0 / wsum) : vertex_attr(facet, 0, 0);
    a.world = x;
    return a;
}

std::vector<ClipRing> RenderContext::clip_rings(int facet, const std::vector<Ring3>& piece) const {
    std::vector<ClipRing> out(piece.size());
    for (size_t r = 0; r < piece.size(); ++r) {
        out[r].resize(piece[r].size());
        for (size_t i = 0; i < piece[r].size(); ++i) out[r][i] = {cam_.clip(piece[r][i]), interpolate(facet, piece[r][i])};
    }
    return out;
}

bool RenderContext::project(int facet, ScreenFacet& out) const {
    // project_facet(cam_, clip_rings(facet), ...) ring by ring through one reused buffer.
    const Facet& f = scene_.facets[facet];
    out.facet = facet;
    out.id = f.id;
    out.rings.clear();
    out.rings.reserve(f.rings.size());
    thread_local ClipRing ring;
    for (size_t r = 0; r < f.rings.size(); ++r) {
        ring.resize(f.rings[r].size());
        for (size_t i = 0; i < f.rings[r].size(); ++i) ring[i] = {cam_.clip(f.rings[r][i]), vertex_attr(facet, r, i)};
        project_ring(cam_, ring, out);
    }
    return !out.rings.empty();
}

Attr RenderContext::attr_at(int facet, const Vec2& raster) const {
    const double nx = 2.0 * raster.x / cam_.width - 1.0, ny = 1.0 - 2.0 * raster.y / cam_.height;
    const Vec4 a = inv_viewproj_ * Vec4(nx, ny, -1.0, 1.0), b = inv_viewproj_ * Vec4(nx, ny, 1.0, 1.0);
    const Vec3 p = Vec3(a) / a.w, q = Vec3(b) / b.w;
    const Facet& f = scene_.facets[facet];
    const Vec3& n = normal_[facet];
    const Vec3& v0 = f.rings[0][0];
    const double den = glm::dot(n, q - p);
    const double t = den != 0 ? glm::dot(n, v0 - p) / den : 0.0;
    return interpolate(facet, p + (q - p) * t);
}

Vec3 RenderContext::color(int facet, const Attr& a, uint32_t shadowed, const Vec3& texel) const {
    if (texel == Vec3(1)) return color(facet, a, shadowed);
    Material m = material(facet);
    m.color *= texel;
    switch (mode_) {
        case ShadingMode::flat: {
            const Vec3& c = flat_at_[facet];
            return illuminate(lights_, scene_.ambient, m, c, normal_[facet] * side_[facet], cam_.to_eye(c), shadowed);
        }
        case ShadingMode::gouraud: return color(facet, a, shadowed) * texel;
        case ShadingMode::phong: {
            const double l = glm::length(a.normal);
            const Vec3 n = l > 0 ? a.normal / l : normal_[facet] * side_[facet];
            return illuminate(lights_, scene_.ambient, m, a.world, n, cam_.to_eye(a.world), shadowed);
        }
    }
    return Vec3(0);
}

Vec3 RenderContext::color(int facet, const Attr& a, uint32_t shadowed) const {
    switch (mode_) {
        case ShadingMode::flat: {
            if (!shadowed) return flat_[facet];
            const Vec3& c = flat_at_[facet];
            return illuminate(lights_, scene_.ambient, material(facet), c, normal_[facet] * side_[facet], cam_.to_eye(c),
                              shadowed);
        }
        case ShadingMode::gouraud: {
            if (!shadowed) return a.color;
            const Material& m = material(facet);
            const Vec3 ambient = m.ka * scene_.ambient * m.color;
            const uint32_t all = lights_.size() >= 32 ? ~0u : (1u << lights_.size()) - 1;
            if ((shadowed & all) == all) return ambient;
            const double l = glm::length(a.normal);
            const Vec3 n = l > 0 ? a.normal / l : normal_[facet] * side_[facet];
            Vec3 c = a.color;
            for (size_t j = 0; j < lights_.size() && j < 32; ++j)
                if (shadowed >> j & 1u) c -= light_term(lights_[j], m, a.world, n, cam_.to_eye(a.world));
            return glm::max(c, ambient);
        }
        case ShadingMode::phong: {
            const double l = glm::length(a.normal);
            const Vec3 n = l > 0 ? a.normal / l : normal_[facet] * side_[facet];
            return illuminate(lights_, scene_.ambient, material(facet), a.world, n, cam_.to_eye(a.world), shadowed);
        }
    }
    return Vec3(0);
}

void compute_vertex_normals(Scene& scene) {
    struct Hash {
        size_t operator()(const Vec3& p) const {
            const std::hash<double> h;
            return h(p.x) * 73856093u ^ h(p.y) * 19349663u ^ h(p.z) * 83492791u;
        }
    };
    std::unordered_map<Vec3, Vec3, Hash> acc;
    acc.reserve(scene.facets.size() * 2);
    for (const Facet& f : scene.facets) {
        const Vec3 n = facet_normal(f);
        for (const Ring3& r : f.rings)
            for (const Vec3& p : r) acc[p] += n;
    }
    for (Facet& f : scene.facets) {
        if (!f.normals.empty()) continue;
        f.normals.resize(f.rings.size());
        for (size_t r = 0; r < f.rings.size(); ++r) {
            f.normals[r].resize(f.rings[r].size());
            for (size_t i = 0; i < f.rings[r].size(); ++i) {
                const Vec3 s = acc[f.rings[r][i]];
                const double l = glm::length(s);
                f.normals[r][i] = l > 0 ? s / l : facet_normal(f);
            }
        }
    }
}

}  // namespace avis
