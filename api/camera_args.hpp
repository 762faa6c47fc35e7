// The pinned camera flags (README, "The command line"), shared by every front end that renders a
// view (the CLI's commands, the Python module): `--eye --target --up --fov --ortho --size`. Parsed before any work; the camera is chosen
// once the scene is loaded: the flags, else the scene file's camera, else one fitted to the
// scene's bounding box.
#pragma once

#include "core/camera.hpp"
#include "core/error.hpp"
#include "core/scene.hpp"

#include <optional>
#include <string>
#include <utility>

namespace avis::api {

// The flags as given on the command line.
struct CameraArgs {
    std::string eye, target, up = "0,1,0";
    double fov = 40;
    bool fov_set = false;
    bool ortho = false;
    std::string size;  // empty: the scene file's, or 800x600
};

// The flags parsed and validated (errors name the flag).
struct CameraFlags {
    std::optional<Vec3> eye, target;
    Vec3 up{0, 1, 0};
    double fov = 40;
    bool fov_set = false, ortho = false;
    std::optional<std::pair<int, int>> size;
};
Result<CameraFlags> parse_camera_flags(const CameraArgs& c);

// The view of `scene`: with --eye the flags (size from --size, else the scene file's); else the
// scene file's camera (with --fov, --ortho, --target applied); else fitted to `bounds` at --size
// or 800x600. `fitted` says whether the last case was taken (the CLI then prints the flags).
CameraSpec choose_camera(const CameraFlags& f, const Scene& scene, const Bounds& bounds, bool& fitted);

}  // namespace avis::api
