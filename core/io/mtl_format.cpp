// Wavefront MTL: the materials an OBJ names with mtllib and usemtl. Read: newmtl, Kd r g b (the
// colour), Ns (the specular exponent), d (opacity: Kt) and Tr (1 - d), map_Kd [-clamp on|off]
// [other options] file (a PNG texture, sRGB, relative to the MTL file's folder). The other
// statements are ignored.
#include "core/io/image.hpp"
#include "core/io/io.hpp"
#include "core/io/mesh_soup.hpp"
#include "core/io/internal/text_scan.hpp"

#include <algorithm>
#include <filesystem>
#include <map>

namespace avis {

namespace {

struct MtlEntry {
    Material material;
    std::string texture;  // path, empty: none
    TextureWrap wrap = TextureWrap::repeat;
};

Status read_mtl(const std::string& path, std::map<std::string, MtlEntry, std::less<>>& out) {
    auto data = read_file_bytes(path);
    if (!data) return data.error();
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    TextScanner sc(*data);
    std::string_view tok;
    MtlEntry* cur = nullptr;
    auto fail = [&](int line, std::string msg) { return Error{path, line, std::move(msg)}; };
    while (sc.next(tok)) {
        const int line = sc.line();
        if (tok == "newmtl") {
            if (!sc.next_on_line(tok)) return fail(line, "newmtl without a name");
            cur = &out[std::string(tok)];
            cur->material.name = std::string(tok);
        } else if (tok == "Kd" || tok == "Ns" || tok == "d" || tok == "Tr") {
            if (!cur) return fail(line, std::string(tok) + " before any newmtl");
            const std::string key(tok);
            double v[3];
            const int n = key == "Kd" ? 3 : 1;
            for (int k = 0; k < n; ++k) {
                if (!sc.next_on_line(tok) || !parse_double(tok, v[k]) || !std::isfinite(v[k]))
                    return fail(line, key + ": expected " + (n == 3 ? "3 numbers" : "a number"));
            }
            if (key == "Kd") cur->material.color = Vec3(v[0], v[1], v[2]);
            else if (key == "Ns") cur->material.n = v[0];
            else if (key == "d") cur->material.kt = std::clamp(v[0], 0.0, 1.0);
            else cur->material.kt = std::clamp(1 - v[0], 0.0, 1.0);
        } else if (tok == "map_Kd") {
            if (!cur) return fail(line, "map_Kd before any newmtl");
            std::string file;
            while (sc.next_on_line(tok)) {
                if (tok == "-clamp") {
                    if (!sc.next_on_line(tok)) return fail(line, "map_Kd: -clamp without on or off");
                    cur->wrap = tok == "on" ? TextureWrap::clamp : TextureWrap::repeat;
                } else {
                    file = std::string(tok);  // the file is the last token (options come first)
                }
            }
            if (file.empty()) return fail(line, "map_Kd without a file");
            cur->texture = (dir / file).string();
        }
        sc.skip_line();
    }
    return Ok{};
}

}  // namespace

Status add_obj_materials(Scene& scene, const MeshSoup& m, const std::string& obj_path, std::vector<int>& face_material) {
    const std::filesystem::path dir = std::filesystem::path(obj_path).parent_path();
    std::map<std::string, MtlEntry, std::less<>> mtl;
    for (const std::string& lib : m.mtllibs) {
        const std::string p = (dir / lib).string();
        std::error_code ec;
        if (!std::filesystem::exists(p, ec)) {  // an OBJ often names an MTL it came without
            scene.report.warnings.push_back(p + ": no such MTL file (mtllib of " + obj_path + "): its materials are the default");
            continue;
        }
        if (auto st = read_mtl(p, mtl); !st) return st.error();
    }
    std::vector<int> scene_index(m.material_names.size(), 0);
    std::map<std::string, int> textures;  // path -> index into scene.textures
    for (size_t i = 0; i < m.material_names.size(); ++i) {
        const auto it = mtl.find(m.material_names[i]);
        if (it == mtl.end()) {
            scene.report.warnings.push_back(obj_path + ": usemtl '" + m.material_names[i] +
                                            "' is not in its mtllib files: the default material");
            continue;
        }
        Material mat = it->second.material;
        if (!it->second.texture.empty()) {
            auto [t, fresh] = textures.try_emplace(it->second.texture, int(scene.textures.size()));
            if (fresh) {
                auto tex = load_texture(it->second.texture, false, it->second.wrap);
                if (!tex) return tex.error();
                scene.textures.push_back(*tex);
            }
            mat.texture = t->second;
        }
        scene_index[i] = int(scene.materials.size());
        scene.materials.push_back(mat);
    }
    face_material.resize(m.face_material.size());
    for (size_t f = 0; f < m.face_material.size(); ++f)
        face_material[f] = m.face_material[f] < 0 ? 0 : scene_index[size_t(m.face_material[f])];
    return Ok{};
}

}  // namespace avis
