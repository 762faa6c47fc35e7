// load_scene_file: the JSON scene format of docs/SCENES.md (objects from mesh files or inline
// polygons with holes, per-object transform lists, materials by name, lights, ambient,
// background, and the camera as look-at or as the classic viewing parameters). Every error names
// the file; syntax errors give the line; unknown keys and wrong types give the JSON path.
#include "core/io/image.hpp"
#include "core/io/io.hpp"
#include "core/io/mesh_soup.hpp"
#include "core/io/internal/scene_checks.hpp"

#include <nlohmann/json.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <filesystem>
#include <map>
#include <set>

namespace avis {
namespace {

using json = nlohmann::json;

// Thrown inside this file only, turned into an Error at the top.
struct Bad {
    std::string where, what;
};

[[noreturn]] void bad(const std::string& where, const std::string& what) { throw Bad{where, what}; }

void only_keys(const json& j, const std::string& where, std::initializer_list<const char*> allowed) {
    if (!j.is_object()) bad(where, "expected an object");
    for (auto it = j.begin(); it != j.end(); ++it) {
        bool ok = false;
        for (const char* a : allowed) ok = ok || it.key() == a;
        if (!ok) {
            std::string list;
            for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
            bad(where, "unknown key '" + it.key() + "' (allowed: " + list + ")");
        }
    }
}

double num(const json& j, const std::string& where) {
    if (!j.is_number()) bad(where, "expected a number");
    const double v = j.get<double>();
    if (!std::isfinite(v)) bad(where, "number is not finite");
    return v;
}

Vec3 vec3(const json& j, const std::string& where) {
    if (!j.is_array() || j.size() != 3) bad(where, "expected an array of 3 numbers");
    return {num(j[0], where + "[0]"), num(j[1], where + "[1]"), num(j[2], where + "[2]")};
}

// A scalar (grey) or an [r, g, b] triple.
Vec3 rgb(const json& j, const std::string& where) {
    if (j.is_number()) return Vec3(num(j, where));
    if (!j.is_array() || j.size() != 3) bad(where, "expected a number or an array of 3 numbers");
    return vec3(j, where);
}

int integer(const json& j, const std::string& where, int lo, int hi) {
    if (!j.is_number_integer()) bad(where, "expected an integer");
    const auto v = j.get<int64_t>();
    if (v < lo || v > hi) bad(where, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return int(v);
}

bool boolean(const json& j, const std::string& where) {
    if (!j.is_boolean()) bad(where, "expected true or false");
    return j.get<bool>();
}

std::string str(const json& j, const std::string& where) {
    if (!j.is_string()) bad(where, "expected a string");
    return j.get<std::string>();
}

void size2(const json& j, const std::string& where, int& w, int& h) {
    if (!j.is_array() || j.size() != 2) bad(where, "expected [width, height]");
    w = integer(j[0], where + "[0]", 1, 1 << 16);
    h = integer(j[1], where + "[1]", 1, 1 << 16);
}

Material material(const std::string& name, const json& j, const std::string& where) {
    only_keys(j, where, {"color", "ka", "kd", "ks", "n", "kt", "texture", "texture_wrap", "texture_linear"});
    Material m;
    m.name = name;
    if (j.contains("color")) m.color = rgb(j["color"], where + ".color");
    if (j.contains("ka")) m.ka = num(j["ka"], where + ".ka");
    if (j.contains("kd")) m.kd = num(j["kd"], where + ".kd");
    if (j.contains("ks")) m.ks = num(j["ks"], where + ".ks");
    if (j.contains("n")) m.n = num(j["n"], where + ".n");
    if (j.contains("kt")) m.kt = num(j["kt"], where + ".kt");
    if (m.kt < 0 || m.kt > 1) bad(where + ".kt", "expected a number in [0, 1] (1 = opaque)");
    if (m.n < 0) bad(where + ".n", "expected a non-negative exponent");
    return m;
}

// One step of a transform list, as a matrix.
Mat4 step(const json& j, const std::string& where) {
    if (!j.is_object() || j.size() != 1)
        bad(where, "expected an object with one key: translate, scale, rotate_x, rotate_y, rotate_z, rotate or matrix");
    const std::string key = j.begin().key();
    const json& v = j.begin().value();
    const std::string w = where + "." + key;
    const Mat4 I(1.0);
    if (key == "translate") return glm::translate(I, vec3(v, w));
    if (key == "scale") return glm::scale(I, v.is_number() ? Vec3(num(v, w)) : vec3(v, w));
    if (key == "rotate_x") return glm::rotate(I, glm::radians(num(v, w)), Vec3(1, 0, 0));
    if (key == "rotate_y") return glm::rotate(I, glm::radians(num(v, w)), Vec3(0, 1, 0));
    if (key == "rotate_z") return glm::rotate(I, glm::radians(num(v, w)), Vec3(0, 0, 1));
    if (key == "rotate") {
        only_keys(v, w, {"axis", "degrees"});
        if (!v.contains("axis") || !v.contains("degrees")) bad(w, "expected {\"axis\": [x, y, z], \"degrees\": d}");
        const Vec3 axis = vec3(v["axis"], w + ".axis");
        if (axis == Vec3(0)) bad(w + ".axis", "the rotation axis is the zero vector");
        return glm::rotate(I, glm::radians(num(v["degrees"], w + ".degrees")), glm::normalize(axis));
    }
    if (key == "matrix") {
        // Row-major as written: [[m00, m01, m02, m03], ...]; GLM is column-major.
        if (!v.is_array() || v.size() != 4) bad(w, "expected 4 rows of 4 numbers");
        Mat4 m(1.0);
        for (int r = 0; r < 4; ++r) {
            const json& row = v[size_t(r)];
            if (!row.is_array() || row.size() != 4) bad(w, "expected 4 rows of 4 numbers");
            for (int c = 0; c < 4; ++c)
                m[c][r] = num(row[size_t(c)], w + "[" + std::to_string(r) + "][" + std::to_string(c) + "]");
        }
        return m;
    }
    bad(where, "unknown transform '" + key + "' (translate, scale, rotate_x, rotate_y, rotate_z, rotate, matrix)");
}

Mat4 transform_list(const json& j, const std::string& where) {
    if (!j.is_array()) bad(where, "expected a list of transform steps");
    Mat4 m(1.0);
    for (size_t i = 0; i < j.size(); ++i) m = step(j[i], where + "[" + std::to_string(i) + "]") * m;  // applied in order
    const double det = glm::determinant(glm::dmat3(m));
    if (!(det != 0) || !std::isfinite(det)) bad(where, "the transform is singular (it flattens the object)");
    return m;
}

Ring3 ring(const json& j, const std::string& where, const Mat4& m) {
    if (!j.is_array()) bad(where, "expected a list of [x, y, z] points");
    Ring3 r;
    for (size_t i = 0; i < j.size(); ++i) {
        const Vec4 q = m * Vec4(vec3(j[i], where + "[" + std::to_string(i) + "]"), 1.0);
        r.push_back(q.w == 1.0 ? Vec3(q) : Vec3(q) / q.w);
    }
    return r;
}

CameraSpec camera(const json& j, const std::string& where) {
    only_keys(j, where, {"eye", "target", "up", "fov", "size", "ortho", "classic"});
    CameraSpec c;
    if (j.contains("classic")) {
        for (const char* k : {"eye", "target", "up", "fov", "ortho"})
            if (j.contains(k)) bad(where + "." + k, "not allowed with 'classic' (the classic parameters define the view)");
        const json& v = j["classic"];
        const std::string w = where + ".classic";
        only_keys(v, w, {"vrp", "cop", "vpn", "vup", "window", "f", "b", "resolution", "parallel"});
        ViewingParams p;
        if (v.contains("vrp")) p.vrp = vec3(v["vrp"], w + ".vrp");
        if (v.contains("cop")) p.cop = vec3(v["cop"], w + ".cop");
        if (v.contains("vpn")) p.vpn = vec3(v["vpn"], w + ".vpn");
        if (v.contains("vup")) p.vup = vec3(v["vup"], w + ".vup");
        if (v.contains("window")) {
            const json& win = v["window"];
            if (!win.is_array() || win.size() != 4) bad(w + ".window", "expected [umin, umax, vmin, vmax]");
            p.umin = num(win[0], w + ".window[0]");
            p.umax = num(win[1], w + ".window[1]");
            p.vmin = num(win[2], w + ".window[2]");
            p.vmax = num(win[3], w + ".window[3]");
            if (!(p.umin < p.umax && p.vmin < p.vmax)) bad(w + ".window", "expected umin < umax and vmin < vmax");
        }
        if (v.contains("f")) p.f = num(v["f"], w + ".f");
        if (v.contains("b")) p.b = num(v["b"], w + ".b");
        if (v.contains("parallel")) p.parallel = boolean(v["parallel"], w + ".parallel");
        if (v.contains("resolution")) size2(v["resolution"], w + ".resolution", c.width, c.height);
        if (glm::length(p.vpn) == 0) bad(w + ".vpn", "the view-plane normal is the zero vector");
        c.ortho = p.parallel;
        c.classic = p;
    } else {
        if (j.contains("eye")) c.eye = vec3(j["eye"], where + ".eye");
        if (j.contains("target")) c.target = vec3(j["target"], where + ".target");
        if (j.contains("up")) c.up = vec3(j["up"], where + ".up");
        if (j.contains("fov")) c.fov_deg = num(j["fov"], where + ".fov");
        if (j.contains("ortho")) c.ortho = boolean(j["ortho"], where + ".ortho");
        if (!(c.fov_deg > 0 && c.fov_deg < 180)) bad(where + ".fov", "expected a field of view in (0, 180) degrees");
        if (c.eye == c.target) bad(where, "eye and target are the same point");
    }
    if (j.contains("size")) size2(j["size"], where + ".size", c.width, c.height);
    return c;
}

Light light(const json& j, const std::string& where) {
    only_keys(j, where, {"type", "position", "direction", "intensity"});
    Light l;
    const std::string type = j.contains("type") ? str(j["type"], where + ".type") : "point";
    if (type == "point") {
        if (j.contains("direction")) bad(where + ".direction", "a point light has a position, not a direction");
        if (!j.contains("position")) bad(where, "a point light needs a position");
        l.kind = Light::Kind::point;
        l.position = vec3(j["position"], where + ".position");
    } else if (type == "directional") {
        if (j.contains("position")) bad(where + ".position", "a directional light has a direction, not a position");
        if (!j.contains("direction")) bad(where, "a directional light needs a direction (towards the light)");
        l.kind = Light::Kind::directional;
        l.position = vec3(j["direction"], where + ".direction");
        if (l.position == Vec3(0)) bad(where + ".direction", "the direction is the zero vector");
    } else {
        bad(where + ".type", "expected \"point\" or \"directional\"");
    }
    if (j.contains("intensity")) l.intensity = rgb(j["intensity"], where + ".intensity");
    return l;
}

int line_of(const std::string& text, size_t byte) {
    int line = 1;
    for (size_t i = 0; i < byte && i < text.size(); ++i) line += text[i] == '\n';
    return line;
}

}  // namespace

Result<Scene> load_scene_file(const std::string& path) {
    auto text = read_file_bytes(path);
    if (!text) return text.error();
    json doc;
    try {
        doc = json::parse(*text);
    } catch (const json::parse_error& e) {
        std::string msg = e.what();
        const size_t p = msg.find("syntax error");
        if (p != std::string::npos) msg = msg.substr(p);
        return Error{path, line_of(*text, e.byte == 0 ? 0 : e.byte - 1), "JSON " + msg};
    } catch (const json::exception& e) {  // e.g. out_of_range: a number too large for a double
        std::string msg = e.what();
        const size_t p = msg.find("] ");
        return Error{path, 0, "JSON: " + (p == std::string::npos ? msg : msg.substr(p + 2))};
    }
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    Scene scene;
    try {
        only_keys(doc, "scene", {"objects", "materials", "lights", "ambient", "background", "camera"});
        std::map<std::string, int> mat_index{{"default", 0}};
        if (doc.contains("materials")) {
            const json& ms = doc["materials"];
            if (!ms.is_object()) bad("materials", "expected an object {\"name\": {...}, ...}");
            for (auto it = ms.begin(); it != ms.end(); ++it) {
                const std::string mw = "materials." + it.key();
                Material m = material(it.key(), it.value(), mw);
                if (it.value().contains("texture")) {  // a PNG, relative to the scene file's folder
                    std::filesystem::path tp = str(it.value()["texture"], mw + ".texture");
                    if (tp.is_relative()) tp = dir / tp;
                    TextureWrap wrap = TextureWrap::repeat;
                    if (it.value().contains("texture_wrap")) {
                        const std::string w = str(it.value()["texture_wrap"], mw + ".texture_wrap");
                        if (w != "repeat" && w != "clamp") bad(mw + ".texture_wrap", "expected 'repeat' or 'clamp'");
                        wrap = w == "clamp" ? TextureWrap::clamp : TextureWrap::repeat;
                    }
                    const bool linear = it.value().contains("texture_linear") &&
                                        boolean(it.value()["texture_linear"], mw + ".texture_linear");
                    auto tex = load_texture(tp.string(), linear, wrap);
                    if (!tex) {
                        Error e = tex.error();
                        e.message += " (texture of " + mw + " in " + path + ")";
                        return e;
                    }
                    m.texture = int(scene.textures.size());
                    scene.textures.push_back(*tex);
                } else if (it.value().contains("texture_wrap") || it.value().contains("texture_linear")) {
                    bad(mw, "texture_wrap and texture_linear need a 'texture'");
                }
                if (it.key() == "default") {
                    scene.materials[0] = m;
                } else {
                    mat_index[it.key()] = int(scene.materials.size());
                    scene.materials.push_back(m);
                }
            }
        }
        auto mat = [&](const json& j, const std::string& where) {
            const std::string name = str(j, where);
            auto it = mat_index.find(name);
            if (it == mat_index.end()) bad(where, "unknown material '" + name + "'");
            return it->second;
        };
        if (doc.contains("ambient")) scene.ambient = rgb(doc["ambient"], "ambient");
        if (doc.contains("background")) scene.background = rgb(doc["background"], "background");
        if (doc.contains("lights")) {
            const json& ls = doc["lights"];
            if (!ls.is_array()) bad("lights", "expected a list of lights");
            for (size_t i = 0; i < ls.size(); ++i) scene.lights.push_back(light(ls[i], "lights[" + std::to_string(i) + "]"));
        }
        if (doc.contains("camera")) scene.camera = camera(doc["camera"], "camera");

        if (!doc.contains("objects")) bad("scene", "no 'objects' list");
        const json& objs = doc["objects"];
        if (!objs.is_array()) bad("objects", "expected a list of objects");
        int next_id = 0;  // facet ids run over all objects, in file order
        for (size_t o = 0; o < objs.size(); ++o) {
            const std::string where = "objects[" + std::to_string(o) + "]";
            const json& j = objs[o];
            only_keys(j, where, {"name", "mesh", "polygons", "material", "transform"});
            if (j.contains("mesh") == j.contains("polygons")) bad(where, "expected exactly one of 'mesh' and 'polygons'");
            Object obj;
            obj.name = j.contains("name") ? str(j["name"], where + ".name") : "object" + std::to_string(o);
            if (j.contains("transform")) obj.transform = transform_list(j["transform"], where + ".transform");
            const int om = j.contains("material") ? mat(j["material"], where + ".material") : 0;
            obj.first_facet = scene.facets.size();
            const int oi = int(scene.objects.size());
            if (j.contains("mesh")) {
                std::filesystem::path mp = str(j["mesh"], where + ".mesh");
                if (mp.is_relative()) mp = dir / mp;
                auto soup = read_mesh_soup(mp.string());
                if (!soup) {
                    Error e = soup.error();
                    e.message += " (mesh of " + where + " in " + path + ")";
                    return e;
                }
                if (soup->faces.size() > size_t(std::numeric_limits<int>::max() - next_id))
                    bad(where + ".mesh", "too many faces for 32-bit facet ids");
                add_soup(scene, *soup, next_id, om, oi, obj.transform);
                next_id += int(soup->faces.size());
            } else {
                const json& ps = j["polygons"];
                if (!ps.is_array()) bad(where + ".polygons", "expected a list of polygons");
                for (size_t p = 0; p < ps.size(); ++p) {
                    const std::string pw = where + ".polygons[" + std::to_string(p) + "]";
                    only_keys(ps[p], pw, {"rings", "material", "uv"});
                    if (!ps[p].contains("rings")) bad(pw, "a polygon needs 'rings' (outer boundary, then holes)");
                    const json& rs = ps[p]["rings"];
                    if (!rs.is_array() || rs.empty()) bad(pw + ".rings", "expected a non-empty list of rings");
                    std::vector<Ring3> rings;
                    for (size_t r = 0; r < rs.size(); ++r)
                        rings.push_back(ring(rs[r], pw + ".rings[" + std::to_string(r) + "]", obj.transform));
                    const int pm = ps[p].contains("material") ? mat(ps[p]["material"], pw + ".material") : om;
                    // Texture coordinates: [u, v] per vertex, rings of the shape of 'rings'.
                    std::vector<std::vector<Vec2>> uvs;
                    if (ps[p].contains("uv")) {
                        const json& us = ps[p]["uv"];
                        const std::string uw = pw + ".uv";
                        if (!us.is_array() || us.size() != rings.size()) bad(uw, "expected one list of [u, v] per ring");
                        for (size_t r = 0; r < us.size(); ++r) {
                            const std::string rw = uw + "[" + std::to_string(r) + "]";
                            if (!us[r].is_array() || us[r].size() != rings[r].size())
                                bad(rw, "expected " + std::to_string(rings[r].size()) + " [u, v] pairs (one per vertex)");
                            uvs.emplace_back();
                            for (size_t k = 0; k < us[r].size(); ++k) {
                                const std::string kw = rw + "[" + std::to_string(k) + "]";
                                if (!us[r][k].is_array() || us[r][k].size() != 2) bad(kw, "expected [u, v]");
                                uvs.back().emplace_back(num(us[r][k][0], kw + "[0]"), num(us[r][k][1], kw + "[1]"));
                                if (!valid_texture_coordinate(uvs.back().back().x) || !valid_texture_coordinate(uvs.back().back().y))
                                    bad(kw, "texture coordinate beyond 2^20 in magnitude");
                            }
                        }
                    }
                    scene.report.input_vertices += [&] { size_t n = 0; for (auto& r : rings) n += r.size(); return n; }();
                    add_face(scene, next_id++, std::move(rings), pm, oi, {}, std::move(uvs));
                }
            }
            obj.facet_count = scene.facets.size() - obj.first_facet;
            scene.objects.push_back(std::move(obj));
        }
    } catch (const Bad& b) {
        return Error{path, 0, b.where + ": " + b.what};
    } catch (const json::exception& e) {
        return Error{path, 0, std::string("JSON: ") + e.what()};
    }
    finish_report(scene);
    return scene;
}

}  // namespace avis
