#include "api/parse.hpp"

#include "core/io/io.hpp"
#include "core/shading.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <vector>

namespace avis::api {

namespace {

// Splits on commas and parses each part as a finite double.
bool numbers(const std::string& s, std::vector<double>& out) {
    out.clear();
    size_t start = 0;
    while (true) {
        const size_t comma = s.find(',', start);
        const std::string part = s.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        if (part.empty()) return false;
        char* end = nullptr;
        const double v = std::strtod(part.c_str(), &end);
        if (end != part.c_str() + part.size() || !std::isfinite(v)) return false;
        out.push_back(v);
        if (comma == std::string::npos) return true;
        start = comma + 1;
    }
}

}  // namespace

Result<Vec3> parse_vec3(const std::string& flag, const std::string& s) {
    std::vector<double> v;
    if (!numbers(s, v) || v.size() != 3) return Error{"", 0, flag + " '" + s + "': expected three finite numbers X,Y,Z"};
    return Vec3(v[0], v[1], v[2]);
}

Result<std::pair<int, int>> parse_size(const std::string& flag, const std::string& s) {
    const size_t x = s.find('x');
    int w = 0, h = 0;
    if (x != std::string::npos) {
        const auto a = std::from_chars(s.data(), s.data() + x, w);
        const auto b = std::from_chars(s.data() + x + 1, s.data() + s.size(), h);
        if (a.ec == std::errc() && a.ptr == s.data() + x && b.ec == std::errc() && b.ptr == s.data() + s.size() &&
            w >= 1 && h >= 1 && w <= 65536 && h <= 65536)
            return std::make_pair(w, h);
    }
    return Error{"", 0, flag + " '" + s + "': expected WxH with 1 <= W, H <= 65536"};
}

Result<Light> parse_light(const std::string& flag, const std::string& s) {
    std::vector<double> v;
    if (!numbers(s, v) || (v.size() != 3 && v.size() != 4) || (v.size() == 4 && v[3] < 0))
        return Error{"", 0, flag + " '" + s + "': expected X,Y,Z or X,Y,Z,I (I >= 0)"};
    Light l;
    l.kind = Light::Kind::point;
    l.position = Vec3(v[0], v[1], v[2]);
    l.intensity = Vec3(v.size() == 4 ? v[3] : 1.0);
    return l;
}

std::string extension(const std::string& path) {
    const size_t slash = path.find_last_of('/');
    const size_t dot = path.rfind('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    std::string e = path.substr(dot + 1);
    for (char& c : e) c = char(std::tolower((unsigned char)c));
    return e;
}

std::vector<std::string> split_list(const std::string& s) {
    std::vector<std::string> out;
    size_t start = 0;
    while (start <= s.size()) {
        const size_t comma = s.find(',', start);
        const std::string part = s.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        if (!part.empty()) out.push_back(part);
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return out;
}

std::string check_output(const std::string& flag, const std::string& path, std::initializer_list<const char*> exts) {
    if (path.empty()) return "";
    const std::string e = extension(path);
    bool ok = false;
    std::string list;
    for (const char* x : exts) {
        ok = ok || e == x;
        list += std::string(list.empty() ? "." : ", .") + x;
    }
    if (!ok) return flag + " '" + path + "': unsupported extension (use " + list + ")";
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    if (!dir.empty() && !std::filesystem::is_directory(dir)) return flag + " '" + path + "': no such directory";
    return "";
}

Result<std::vector<Light>> parse_lights(const std::vector<std::string>& values) {
    std::vector<Light> lights;
    for (const std::string& s : values) {
        auto l = parse_light("--light", s);
        if (!l) return l.error();
        lights.push_back(*l);
    }
    return lights;
}

Result<Scene> load_input_or_demo(const std::string& input) {
    if (input.empty()) return demo_scene();
    return load_input(input);
}

Result<Scene> load_scene(const std::string& input, const std::vector<Light>& lights, bool normals) {
    auto s = load_input_or_demo(input);
    if (!s) return s;
    if (!lights.empty()) s->lights = lights;
    if (normals) compute_vertex_normals(*s);
    return s;
}

}  // namespace avis::api
