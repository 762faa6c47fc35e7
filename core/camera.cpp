#include "core/camera.hpp"

#include "core/error.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>

namespace avis {

namespace {

// The shortest decimal that reads back as the same double, so that a printed camera line
// reproduces the view bit for bit.
std::string fmt(double v) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}
std::string fmt(const Vec3& v) { return fmt(v.x) + "," + fmt(v.y) + "," + fmt(v.z); }

// Depth range [dmin, dmax] of the bounds' corners along the view direction from `eye`.
void depth_range(const Bounds& b, const Vec3& eye, const Vec3& dir, double& dmin, double& dmax) {
    dmin = std::numeric_limits<double>::infinity();
    dmax = -dmin;
    for (int i = 0; i < 8; ++i) {
        const double d = glm::dot(b.corner(i) - eye, dir);
        dmin = std::min(dmin, d);
        dmax = std::max(dmax, d);
    }
}

}  // namespace

std::string to_string(const Vec3& v) { return "(" + fmt(v) + ")"; }

std::string CameraSpec::flags() const {
    std::string s = "--eye " + fmt(eye) + " --target " + fmt(target) + " --up " + fmt(up) + " --fov " + fmt(fov_deg) +
                    " --size " + std::to_string(width) + "x" + std::to_string(height);
    if (ortho) s += " --ortho";
    return s;
}

Vec3 Camera::to_eye(const Vec3& p) const {
    if (ortho()) return Vec3(glm::transpose(view)[2]);  // the view's +z axis, in world space
    const Vec3 d = eye - p;
    const double l = glm::length(d);
    return l > 0 ? d / l : Vec3(0, 0, 1);
}

Camera Camera::scaled(int n) const {
    Camera c = *this;
    c.width = width * n;
    c.height = height * n;
    return c;
}

Result<Camera> make_camera(const CameraSpec& spec, const Bounds& scene) {
    Camera cam;
    cam.spec = spec;
    cam.width = spec.width;
    cam.height = spec.height;
    if (spec.width <= 0 || spec.height <= 0 || spec.width > 65536 || spec.height > 65536 ||
        double(spec.width) * spec.height > 1e9)
        return Error{"", 0, "image size " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                                " is out of range (1..65536 per side, at most 1e9 pixels)"};
    const double aspect = double(spec.width) / spec.height;
    const Bounds b = scene.empty() ? Bounds{Vec3(-1), Vec3(1)} : scene;
    const double size = std::max(b.diagonal(), 1e-300);

    if (spec.classic) {
        const ViewingParams& c = *spec.classic;
        if (!finite(c.vrp) || !finite(c.cop) || !finite(c.vpn) || !finite(c.vup))
            return Error{"", 0, "classic camera: VRP, COP, VPN and VUP must be finite"};
        const double ln = glm::length(c.vpn);
        if (!(ln > 0)) return Error{"", 0, "classic camera: VPN is the zero vector"};
        const Vec3 n = c.vpn / ln;
        if (!(glm::length(glm::cross(c.vup, n)) > 0)) return Error{"", 0, "classic camera: VUP is parallel to VPN"};
        if (!(c.umin < c.umax && c.vmin < c.vmax)) return Error{"", 0, "classic camera: empty window"};
        cam.eye = c.cop;
        cam.view = glm::lookAt(c.cop, c.cop - n, c.vup);
        // VRP in view coordinates: the window is centred there, on the plane z = vz.
        const Vec3 v = Vec3(cam.view * Vec4(c.vrp, 1.0));
        const double d = -v.z;  // distance from COP to the view plane
        if (c.parallel) {
            cam.near = d - c.f;
            cam.far = d + c.b;
            if (!(cam.near < cam.far)) return Error{"", 0, "classic camera: front plane is not in front of back plane"};
            cam.proj = glm::ortho(v.x + c.umin, v.x + c.umax, v.y + c.vmin, v.y + c.vmax, cam.near, cam.far);
        } else {
            if (!(d > 0)) return Error{"", 0, "classic camera: the view plane (through VRP) is not in front of COP"};
            cam.near = d - c.f;
            cam.far = d + c.b;
            if (!(cam.near > 0)) return Error{"", 0, "classic camera: the front plane is behind COP (f >= |COP-VRP|)"};
            if (!(cam.near < cam.far)) return Error{"", 0, "classic camera: front plane is not in front of back plane"};
            const double s = cam.near / d;
            cam.proj = glm::frustum((v.x + c.umin) * s, (v.x + c.umax) * s, (v.y + c.vmin) * s, (v.y + c.vmax) * s,
                                    cam.near, cam.far);
        }
        cam.viewproj = cam.proj * cam.view;
        return cam;
    }

    if (!finite(spec.eye) || !finite(spec.target) || !finite(spec.up))
        return Error{"", 0, "camera: eye, target and up must be finite"};
    const Vec3 dir = spec.target - spec.eye;
    const double dist = glm::length(dir);
    if (!(dist > 0)) return Error{"", 0, "camera: eye and target are the same point"};
    if (!(glm::length(glm::cross(dir / dist, spec.up)) > 1e-12 * glm::length(spec.up)))
        return Error{"", 0, "camera: up vector is zero or parallel to the view direction"};
    if (!(spec.fov_deg > 0 && spec.fov_deg < 180)) return Error{"", 0, "camera: --fov must be in (0, 180) degrees"};

    cam.eye = spec.eye;
    cam.view = glm::lookAt(spec.eye, spec.target, spec.up);
    double dmin, dmax;
    depth_range(b, spec.eye, dir / dist, dmin, dmax);
    // Far: just past the farthest corner. Near: just before the nearest corner, or a small
    // fraction of the scene's size when the eye is inside (or close to) the bounds.
    cam.far = std::max(dmax, 0.0) * (1 + 1e-6) + size * 1e-3;
    cam.near = std::max(dmin * (1 - 1e-6) - size * 1e-3, size * 1e-4);
    if (!(cam.near < cam.far)) cam.near = cam.far * 1e-4;
    const double fov = glm::radians(spec.fov_deg);
    if (spec.ortho) {
        const double h = dist * std::tan(fov / 2);
        // Parallel projection keeps what is behind the eye plane too: near may be negative.
        cam.near = dmin * (1 + 1e-6) - size * 1e-3;
        cam.far = dmax * (1 + 1e-6) + size * 1e-3;
        cam.proj = glm::ortho(-h * aspect, h * aspect, -h, h, cam.near, cam.far);
    } else {
        cam.proj = glm::perspective(fov, aspect, cam.near, cam.far);
    }
    cam.viewproj = cam.proj * cam.view;
    return cam;
}

CameraSpec fit_camera(const Bounds& scene, int width, int height, double fov_deg, bool ortho) {
    const Bounds b = scene.empty() ? Bounds{Vec3(-1), Vec3(1)} : scene;
    CameraSpec s;
    s.width = width;
    s.height = height;
    s.fov_deg = fov_deg;
    s.ortho = ortho;
    s.up = {0, 1, 0};
    s.target = b.center();
    // A three-quarter view from the front (+z), a little from the right and above.
    const Vec3 dir = glm::normalize(Vec3(0.35, 0.3, 1.0));
    const Vec3 fwd = -dir;
    const Vec3 right = glm::normalize(glm::cross(fwd, s.up));
    const Vec3 up = glm::cross(right, fwd);
    const double aspect = double(width) / height;
    const double ty = std::tan(glm::radians(fov_deg) / 2), tx = ty * aspect;
    // The smallest distance along `dir` at which every corner is inside the view pyramid.
    double dist = 0;
    for (int i = 0; i < 8; ++i) {
        const Vec3 q = b.corner(i) - s.target;
        const double z = glm::dot(q, fwd);  // along the view direction, relative to the target
        const double zp = ortho ? 0.0 : z;  // parallel projection: the extent does not shrink with depth
        dist = std::max(dist, std::abs(glm::dot(q, right)) / tx - zp);
        dist = std::max(dist, std::abs(glm::dot(q, up)) / ty - zp);
        dist = std::max(dist, -z);  // the eye outside the box
    }
    dist = std::max(dist * 1.05, b.diagonal() * 0.01 + 1e-300);
    s.eye = s.target + dir * dist;
    return s;
}

}  // namespace avis
