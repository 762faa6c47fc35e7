// A benchmark's scene and camera arguments: a mesh or scene file, or gen:KIND:N, a scene of
// core/generators (e.g. gen:icosphere:5, gen:bumpy:1000000); the camera from the flags given,
// fitted to the scene for the others. Errors (a malformed gen:, an unknown kind, no facets) name
// the argument.
#pragma once

#include "core/camera.hpp"
#include "core/generators.hpp"
#include "core/io/io.hpp"

#include <cstdlib>
#include <string>

namespace avis::bench {

inline Result<Scene> scene_arg(const std::string& arg) {
    Result<Scene> scene = Error{arg, 0, "no scene"};
    if (arg.rfind("gen:", 0) == 0) {
        const size_t colon = arg.find(':', 4);
        char* end = nullptr;
        const long n = colon == std::string::npos ? -1 : std::strtol(arg.c_str() + colon + 1, &end, 10);
        if (n < 0 || n > (1L << 30) || end == arg.c_str() + colon + 1 || *end != '\0')
            return Error{arg, 0, "expected gen:KIND:N (N a count)"};
        scene = gen::generate(arg.substr(4, colon - 4), int(n)).scene;
    } else {
        scene = load_input(arg);
    }
    if (scene && scene->facets.empty()) return Error{arg, 0, "no facets (an unknown generator kind, or an empty scene)"};
    return scene;
}

// The camera of W x H pixels: `spec`'s eye and target where given (have_eye, have_target), else
// fitted to `bounds` (fov spec.fov_deg); a target alone defaults to the centre of the bounds.
inline Result<Camera> camera_arg(const Bounds& bounds, CameraSpec spec, bool have_eye, bool have_target, int W, int H) {
    if (!have_eye) {
        const CameraSpec fit = fit_camera(bounds, W, H, spec.fov_deg, false);
        spec.eye = fit.eye, spec.up = fit.up;
        if (!have_target) spec.target = fit.target;
    } else if (!have_target) {
        spec.target = (bounds.lo + bounds.hi) * 0.5;
    }
    spec.width = W, spec.height = H;
    return make_camera(spec, bounds);
}

}  // namespace avis::bench
