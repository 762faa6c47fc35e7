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
    for (size_t i = 0; i < n; ++i) {
        const Facet& f = scene.facets[i];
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
