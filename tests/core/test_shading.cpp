// core/shading's illumination terms against closed-form values: ambient Ka Ia Iobj, Lambert
// Kd <N,L> Iobj Ij and Phong Ks <R,V>^n Ij for point and directional lights, lights behind the
// surface, per-channel intensities, and the shadow mask dropping exactly the masked lights.
#include "core/shading.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace avis;

namespace {

Material material(double ka, double kd, double ks, double n, Vec3 color) {
    Material m;
    m.ka = ka, m.kd = kd, m.ks = ks, m.n = n, m.color = color;
    return m;
}

Light point(Vec3 p, Vec3 i = Vec3(1)) {
    Light l;
    l.kind = Light::Kind::point;
    l.position = p;
    l.intensity = i;
    return l;
}

Light directional(Vec3 towards, Vec3 i = Vec3(1)) {
    Light l;
    l.kind = Light::Kind::directional;
    l.position = towards;
    l.intensity = i;
    return l;
}

void check_near(const Vec3& got, const Vec3& want) {
    INFO("got " << got.x << " " << got.y << " " << got.z << ", want " << want.x << " " << want.y << " " << want.z);
    CHECK(glm::length(got - want) <= 1e-12);
}

}  // namespace

TEST_CASE("light_term: Lambert only, point light at 60 degrees from the normal", "[shading]") {
    const Material m = material(0.1, 0.5, 0, 8, {0.8, 0.4, 0.2});
    // Surface point at the origin, normal +z; the light at (sqrt(3), 0, 1) * 2: <N,L> = 1/2.
    const Light L = point(2.0 * Vec3(std::sqrt(3.0), 0, 1), {1, 0.5, 2});
    const Vec3 n(0, 0, 1), v(0, 0, 1);
    check_near(light_term(L, m, Vec3(0), n, v), 0.5 * 0.5 * Vec3(0.8, 0.4, 0.2) * Vec3(1, 0.5, 2));
    // No distance attenuation: the same direction farther away gives the same term.
    check_near(light_term(point(10.0 * Vec3(std::sqrt(3.0), 0, 1), {1, 0.5, 2}), m, Vec3(0), n, v),
               light_term(L, m, Vec3(0), n, v));
}

TEST_CASE("light_term: Phong highlight <R,V>^n Ij, uncoloured by the material", "[shading]") {
    const Material m = material(0, 0.6, 0.4, 5, {0.2, 0.7, 0.9});
    const Vec3 n(0, 0, 1);
    // Directional light towards (1, 0, 1)/sqrt2: <N,L> = 1/sqrt2, R = (-1, 0, 1)/sqrt2.
    const Light L = directional({1, 0, 1}, {0.5, 1, 1});
    const double nl = 1 / std::sqrt(2.0);
    // Eye exactly along R: <R,V> = 1.
    const Vec3 along_r = glm::normalize(Vec3(-1, 0, 1));
    check_near(light_term(L, m, Vec3(3, 4, 5), n, along_r), 0.6 * nl * m.color * L.intensity + 0.4 * L.intensity);
    // Eye along the normal: <R,V> = 1/sqrt2, highlight 0.4 (1/sqrt2)^5.
    check_near(light_term(L, m, Vec3(3, 4, 5), n, n),
               0.6 * nl * m.color * L.intensity + 0.4 * std::pow(nl, 5) * L.intensity);
    // Eye on the light's side, beyond 90 degrees from R: <R,V> < 0, no highlight.
    check_near(light_term(L, m, Vec3(3, 4, 5), n, glm::normalize(Vec3(1, 0, 0.2))), 0.6 * nl * m.color * L.intensity);
}

TEST_CASE("light_term: a light behind the surface or on the point adds nothing", "[shading]") {
    const Material m = material(0.2, 0.7, 0.5, 10, Vec3(1));
    const Vec3 n(0, 0, 1);
    check_near(light_term(point({0, 0, -1}), m, Vec3(0), n, n), Vec3(0));
    check_near(light_term(directional({0.3, 0.2, -1}), m, Vec3(0), n, n), Vec3(0));
    check_near(light_term(point({1, 0, 0}), m, Vec3(0), n, n), Vec3(0));  // grazing: <N,L> = 0
    check_near(light_term(point({1, 2, 3}), m, Vec3(1, 2, 3), n, n), Vec3(0));  // no direction
}

TEST_CASE("illuminate: ambient plus every unmasked light", "[shading]") {
    const Material m = material(0.25, 0.5, 0.3, 4, {0.5, 1, 0.25});
    const Vec3 ambient(0.4, 0.2, 1), n(0, 0, 1), v(0, 0, 1), p(0);
    const std::vector<Light> lights = {point({0, 0, 2}), directional({0, 1, 1}, {2, 2, 2}), point({-1, 0, 1}, {0, 1, 0})};
    const Vec3 amb = 0.25 * ambient * m.color;
    // Light 0 straight above: Lambert 0.5 Iobj, highlight 0.3 (R = V).
    const Vec3 t0 = 0.5 * m.color + Vec3(0.3);
    // Light 1 at 45 degrees: Lambert 0.5 (1/sqrt2) Iobj Ij, highlight 0.3 (1/sqrt2)^4 Ij.
    const double c = 1 / std::sqrt(2.0);
    const Vec3 t1 = (0.5 * c * m.color + 0.3 * std::pow(c, 4) * Vec3(1)) * Vec3(2);
    // Light 2 at 45 degrees on the other side, green only.
    const Vec3 t2 = (0.5 * c * m.color + 0.3 * std::pow(c, 4) * Vec3(1)) * Vec3(0, 1, 0);
    check_near(illuminate({}, ambient, m, p, n, v), amb);
    check_near(illuminate(lights, ambient, m, p, n, v), amb + t0 + t1 + t2);
    check_near(illuminate(lights, ambient, m, p, n, v, 0b001), amb + t1 + t2);
    check_near(illuminate(lights, ambient, m, p, n, v, 0b010), amb + t0 + t2);
    check_near(illuminate(lights, ambient, m, p, n, v, 0b101), amb + t1);
    check_near(illuminate(lights, ambient, m, p, n, v, 0b111), amb);
    // Each term is light_term's.
    for (const Light& L : lights) CHECK(glm::length(light_term(L, m, p, n, v)) > 0);
    check_near(light_term(lights[0], m, p, n, v), t0);
    check_near(light_term(lights[1], m, p, n, v), t1);
    check_near(light_term(lights[2], m, p, n, v), t2);
}
