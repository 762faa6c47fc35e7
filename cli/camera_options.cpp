// The camera flags of `avis render` and `avis check` (CLI11), parsed by api/camera_args.
#include "cli/commands.hpp"

#include <CLI/CLI.hpp>

namespace avis::cli {

void add_camera_options(CLI::App& app, CameraArgs& c) {
    app.add_option("--eye", c.eye, "Eye position X,Y,Z (default: fitted to the scene)");
    app.add_option("--target", c.target, "Point looked at X,Y,Z (default: the scene's centre)");
    app.add_option("--up", c.up, "Up vector X,Y,Z")->capture_default_str();
    app.add_option("--fov", c.fov, "Vertical field of view in degrees")->capture_default_str()->each([&c](const std::string&) {
        c.fov_set = true;
    });
    app.add_flag("--ortho", c.ortho, "Parallel projection of the same view");
    app.add_option("--size", c.size, "Image size WxH (default: the scene file's, else 800x600)");
}

}  // namespace avis::cli
