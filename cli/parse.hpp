// Flag values: vectors "X,Y,Z", sizes "WxH", lights "X,Y,Z[,I]". Errors name the flag.
#pragma once

#include "core/error.hpp"
#include "core/geometry.hpp"
#include "core/scene.hpp"

#include <string>

namespace avis::cli {

Result<Vec3> parse_vec3(const std::string& flag, const std::string& s);
Result<std::pair<int, int>> parse_size(const std::string& flag, const std::string& s);
Result<Light> parse_light(const std::string& flag, const std::string& s);
// Lower-case extension without the dot ("" when none).
std::string extension(const std::string& path);
// The scene of a command's INPUT argument: the built-in demo scene when `input` is empty.
Result<Scene> load_input_or_demo(const std::string& input);

}  // namespace avis::cli
