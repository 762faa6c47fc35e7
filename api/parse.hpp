// Flag values: vectors "X,Y,Z", sizes "WxH", lights "X,Y,Z[,I]". Errors name the flag.
#pragma once

#include "core/error.hpp"
#include "core/geometry.hpp"
#include "core/scene.hpp"

#include <initializer_list>
#include <string>
#include <vector>

namespace avis::api {

Result<Vec3> parse_vec3(const std::string& flag, const std::string& s);
Result<std::pair<int, int>> parse_size(const std::string& flag, const std::string& s);
Result<Light> parse_light(const std::string& flag, const std::string& s);
// Lower-case extension without the dot ("" when none).
std::string extension(const std::string& path);
// The parts of a comma-separated list, empty parts dropped.
std::vector<std::string> split_list(const std::string& s);
// An output flag's file must have one of `exts` and a directory that exists: checked before any
// work, so that a bad flag costs nothing and leaves nothing behind. "" when fine, else the error.
std::string check_output(const std::string& flag, const std::string& path, std::initializer_list<const char*> exts);
// Every --light value.
Result<std::vector<Light>> parse_lights(const std::vector<std::string>& values);
// The scene of a command's INPUT argument: the built-in demo scene when `input` is empty.
Result<Scene> load_input_or_demo(const std::string& input);
// The same, with `lights` (when not empty) replacing the scene's and, with `normals`, the averaged
// vertex normals (compute_vertex_normals) that Gouraud and Phong shading read.
Result<Scene> load_scene(const std::string& input, const std::vector<Light>& lights, bool normals);

}  // namespace avis::api
