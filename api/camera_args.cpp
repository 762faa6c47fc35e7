#include "api/camera_args.hpp"

#include "api/parse.hpp"

namespace avis::api {

Result<CameraFlags> parse_camera_flags(const CameraArgs& c) {
    CameraFlags f;
    if (!c.size.empty()) {
        auto s = parse_size("--size", c.size);
        if (!s) return s.error();
        f.size = *s;
    }
    if (!c.eye.empty()) {
        auto v = parse_vec3("--eye", c.eye);
        if (!v) return v.error();
        f.eye = *v;
    }
    if (!c.target.empty()) {
        auto v = parse_vec3("--target", c.target);
        if (!v) return v.error();
        f.target = *v;
    }
    auto up = parse_vec3("--up", c.up);
    if (!up) return up.error();
    f.up = *up;
    if (!(c.fov > 0 && c.fov < 180)) return Error{"", 0, "--fov must be in (0, 180) degrees"};
    f.fov = c.fov;
    f.fov_set = c.fov_set;
    f.ortho = c.ortho;
    return f;
}

CameraSpec choose_camera(const CameraFlags& f, const Scene& scene, const Bounds& bounds, bool& fitted) {
    CameraSpec spec;
    fitted = false;
    if (f.eye) {
        spec.eye = *f.eye;
        spec.target = f.target ? *f.target : bounds.center();
        spec.up = f.up;
        spec.fov_deg = f.fov;
        spec.ortho = f.ortho;
        if (scene.camera) {
            spec.width = scene.camera->width;
            spec.height = scene.camera->height;
        }
    } else if (scene.camera) {
        spec = *scene.camera;
        if (f.fov_set) spec.fov_deg = f.fov;
        if (f.ortho) spec.ortho = true;
        if (f.target) spec.target = *f.target;
    } else {
        const int W = f.size ? f.size->first : 800, H = f.size ? f.size->second : 600;
        spec = fit_camera(bounds, W, H, f.fov, f.ortho);
        if (f.target) spec.target = *f.target;
        fitted = true;
    }
    if (f.size) {
        spec.width = f.size->first;
        spec.height = f.size->second;
    }
    return spec;
}

}  // namespace avis::api
