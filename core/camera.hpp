// The pinned camera model: glm::lookAt + glm::perspective (vertical fov)
// or glm::ortho with h = |target - eye| tan(fov/2); near/far from the scene's bounds.
// The classic viewing parameters (VRP, COP, VPN, VUP, window, f, b) map onto the same model
// through an off-axis frustum.
#pragma once

#include "core/geometry.hpp"

#include <optional>
#include <string>

namespace avis {

// The classic formulation (course, "choix des paramètres de visualisation"). The camera sits at
// COP and looks along -VPN; the view plane passes through VRP, perpendicular to VPN; the window
// [umin, umax] x [vmin, vmax] is measured on that plane from VRP along (u, v) = (VUP x VPN, VUP
// projected); the front and back clipping planes lie at distances f and b from VRP (front
// towards the eye). `parallel` gives the parallel projection along -VPN.
struct ViewingParams {
    Vec3 vrp{0}, cop{0, 0, 1}, vpn{0, 0, 1}, vup{0, 1, 0};
    double umin = -1, umax = 1, vmin = -1, vmax = 1;
    double f = 0.5, b = 10;
    bool parallel = false;
};

struct CameraSpec {
    Vec3 eye{0, 0, 5}, target{0}, up{0, 1, 0};
    double fov_deg = 40;  // vertical field of view
    int width = 800, height = 600;
    bool ortho = false;
    std::optional<ViewingParams> classic;  // when set, eye/target/up/fov are derived from it

    std::string flags() const;  // "--eye X,Y,Z --target ... --size WxH [--ortho]"
};

struct Camera {
    CameraSpec spec;
    int width = 0, height = 0;  // raster size (the sample grid when supersampling)
    double near = 0.1, far = 100;
    Mat4 view{1.0}, proj{1.0}, viewproj{1.0};
    Vec3 eye{0};

    bool ortho() const { return spec.classic ? spec.classic->parallel : spec.ortho; }
    // Clip space (homogeneous) of a world point.
    Vec4 clip(const Vec3& world) const { return viewproj * Vec4(world, 1.0); }
    // Raster space of a clip-space point with w > 0: x right, y down, z = ndc z in [-1, 1].
    Vec3 raster(const Vec4& c) const {
        const double iw = 1.0 / c.w;
        return {(c.x * iw + 1.0) * 0.5 * width, (1.0 - c.y * iw) * 0.5 * height, c.z * iw};
    }
    // Direction from a world point towards the eye (constant for parallel projection).
    Vec3 to_eye(const Vec3& p) const;
    // The same view on a grid `n` times finer in each direction (supersampling).
    Camera scaled(int n) const;
};

// Builds the camera for `spec`, choosing near and far from `scene` so that all of the scene in
// front of the eye is kept (when the eye is inside the bounds, near is a small fraction of the
// scene's size). Errors name the problem (degenerate up vector, eye == target, ...).
struct Error;
template <class T> class Result;
Result<Camera> make_camera(const CameraSpec& spec, const Bounds& scene);

// A camera fitted to the scene: looks at the centre of the bounds from a fixed direction,
// far enough that all 8 corners of the bounding box are inside the view.
CameraSpec fit_camera(const Bounds& scene, int width, int height, double fov_deg, bool ortho);

}  // namespace avis
