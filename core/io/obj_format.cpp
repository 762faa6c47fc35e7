// Wavefront OBJ reader: "v x y z [w | r g b]", "vt u [v [w]]", "vn x y z", "f a[/t][/n] ..." with
// 1-based or negative (relative) indices, "mtllib file ..." and "usemtl name" (the material of the
// faces that follow, resolved by mtl_format.cpp); the other statements of the format (o, g, s,
// l, p, curves and surfaces, ...) are ignored, and so is an unknown statement after the
// first one. A file whose first statement is not an OBJ statement (random bytes, a binary file
// renamed), or that has no statement at all, is not an OBJ file: an error. OpenMesh's OBJ reader
// removes repeated vertices from a face, drops the faces left with fewer than 3 (so later face
// ids shift) and reads float coordinates, so avis parses OBJ itself: every "f" statement is a
// face, in file order.
#include "core/io/io.hpp"
#include "core/io/mesh_soup.hpp"
#include "core/io/internal/text_scan.hpp"

#include <algorithm>

namespace avis {
namespace {

struct Corner {
    int64_t v = 0, t = 0, n = 0;  // raw file indices (0 = absent)
};

// "a", "a/b", "a//c", "a/b/c".
bool split_corner(std::string_view tok, Corner& c) {
    int64_t* slots[3] = {&c.v, &c.t, &c.n};
    for (int k = 0; k < 3; ++k) {
        const size_t slash = tok.find('/');
        std::string_view part = tok.substr(0, slash);
        if (!part.empty()) {
            if (!parse_int(part, *slots[k]) || *slots[k] == 0) return false;  // OBJ indices start at 1
        } else if (k == 0) {
            return false;
        }
        if (slash == std::string_view::npos) return true;
        tok.remove_prefix(slash + 1);
    }
    return false;  // more than two slashes
}

// The statements of the OBJ format (geometry, elements, grouping, display and free-form
// attributes), and "fo", the old name of "f".
bool obj_statement(std::string_view k) {
    static constexpr std::string_view kStatements[] = {
        "v",     "vt",    "vn",   "vp",   "f",      "fo",     "l",       "p",        "o",        "g",
        "s",     "mg",    "usemtl", "mtllib", "cstype", "deg", "bmat",  "step",     "curv",     "curv2",
        "surf",  "parm",  "trim", "hole", "scrv",   "sp",     "end",     "con",      "bevel",    "c_interp",
        "d_interp", "lod", "shadow_obj", "trace_obj", "ctech", "stech", "call", "csh", "maplib", "usemap"};
    for (std::string_view s : kStatements)
        if (k == s) return true;
    return false;
}

}  // namespace

Result<MeshSoup> parse_obj(const std::string& path, std::string_view text) {
    auto fail = [&](int line, std::string msg) { return Error{path, line, std::move(msg)}; };
    TextScanner sc(text);
    MeshSoup m;
    // The faces' corners, resolved once every element is known: face i is corners
    // [starts[i], starts[i + 1]) of the statement on lines[i].
    std::vector<Corner> corners;
    std::vector<size_t> starts{0};
    std::vector<int> lines;
    // Room for what the text can hold (a statement per line at most, a corner per 2 bytes at
    // most, capped at a guess of 3 per line), reserved with the huge-page hint: no regrowth
    // copies, untouched pages cost nothing.
    {
        const size_t nl = size_t(std::count(text.begin(), text.end(), '\n')) + 1;
        reserve_huge(m.points, nl);
        reserve_huge(starts, nl + 1);
        reserve_huge(lines, nl);
        reserve_huge(corners, std::min(text.size() / 2 + 1, 3 * nl));
    }
    std::string_view tok;
    bool first = true;
    int material = -1;  // index into m.material_names of the usemtl in force
    std::vector<int> face_material;

    while (sc.next(tok)) {
        const int line = sc.line();
        if (first && !obj_statement(tok))
            return fail(line, "not an OBJ file: the first statement " + quoted(tok) + " is not an OBJ statement");
        first = false;
        if (tok == "v" || tok == "vn" || tok == "vt") {
            const bool is_v = tok == "v", is_vn = tok == "vn";
            const char* what = is_v ? "vertex" : is_vn ? "normal" : "texture coordinate";
            double c[3] = {0, 0, 0};
            int k = 0;
            for (int got; k < 3 && (got = sc.number(c[k], tok, false));) {
                if (got < 0) return fail(line, std::string(what) + ": bad number " + quoted(tok));
                if (!std::isfinite(c[k])) return fail(line, std::string(what) + ": " + quoted(tok) + " is not finite");
                ++k;
            }
            if (k < (is_v || is_vn ? 3 : 1))
                return fail(line, std::string(what) + ": expected " + (is_v || is_vn ? "3 numbers" : "a number") +
                                      ", found " + std::to_string(k));
            if (m.points.size() + m.normals.size() + m.uvs.size() >= kMaxElements)
                return fail(line, "more than " + std::to_string(kMaxElements) + " elements");
            if (is_v) m.points.emplace_back(c[0], c[1], c[2]);
            else if (is_vn) m.normals.emplace_back(c[0], c[1], c[2]);
            else m.uvs.emplace_back(c[0], c[1]);
        } else if (tok == "mtllib") {
            while (sc.next_on_line(tok)) m.mtllibs.emplace_back(tok);
        } else if (tok == "usemtl") {
            if (!sc.next_on_line(tok)) return fail(line, "usemtl without a material name");
            const auto it = std::find(m.material_names.begin(), m.material_names.end(), tok);
            material = int(it - m.material_names.begin());
            if (it == m.material_names.end()) m.material_names.emplace_back(tok);
        } else if (tok == "f" || tok == "fo") {
            while (sc.next_on_line(tok)) {
                Corner c;
                if (!split_corner(tok, c))
                    return fail(line, "face: bad vertex reference " + quoted(tok));
                // Negative indices count back from the last element defined so far.
                const int64_t counts[3] = {int64_t(m.points.size()), int64_t(m.uvs.size()), int64_t(m.normals.size())};
                int64_t* slots[3] = {&c.v, &c.t, &c.n};
                const char* names[3] = {"vertex", "texture coordinate", "normal"};
                for (int k = 0; k < 3; ++k) {
                    if (*slots[k] >= 0) continue;
                    const int64_t r = counts[k] + *slots[k] + 1;
                    if (r < 1)
                        return fail(line, "face: relative " + std::string(names[k]) + " index " +
                                              std::to_string(*slots[k]) + " reaches before the first of the " +
                                              std::to_string(counts[k]) + " defined so far");
                    *slots[k] = r;
                }
                if (corners.size() - starts.back() >= kMaxElements) return fail(line, "face with too many vertices");
                corners.push_back(c);
            }
            starts.push_back(corners.size());
            lines.push_back(line);
            face_material.push_back(material);
            if (lines.size() >= kMaxElements) return fail(line, "more than " + std::to_string(kMaxElements) + " faces");
        }
        sc.skip_line();
    }

    if (first) return fail(0, "not an OBJ file: no OBJ statement (v, f, ...) in it");

    // Positive indices may refer to elements defined later in the file (as OpenMesh allows).
    const int64_t nv = int64_t(m.points.size()), nt = int64_t(m.uvs.size()), nn = int64_t(m.normals.size());
    m.faces.reserve(lines.size(), corners.size());
    m.face_uvs.reserve(lines.size(), nt ? corners.size() : 0);
    m.face_normals.reserve(lines.size(), nn ? corners.size() : 0);
    for (size_t i = 0; i < lines.size(); ++i) {
        const int line = lines[i];
        bool all_t = starts[i + 1] > starts[i], all_n = all_t;
        for (size_t j = starts[i]; j < starts[i + 1]; ++j) {
            const Corner& c = corners[j];
            if (c.v > nv)
                return fail(line, "face: vertex index " + std::to_string(c.v) + " out of range (the file has " +
                                        std::to_string(nv) + " vertices)");
            if (c.t > nt)
                return fail(line, "face: texture coordinate index " + std::to_string(c.t) +
                                        " out of range (the file has " + std::to_string(nt) + ")");
            if (c.n > nn)
                return fail(line, "face: normal index " + std::to_string(c.n) + " out of range (the file has " +
                                        std::to_string(nn) + ")");
            m.faces.add(int(c.v - 1));
            all_t = all_t && c.t > 0;
            all_n = all_n && c.n > 0;
        }
        m.faces.end_face();
        for (size_t j = starts[i]; all_t && j < starts[i + 1]; ++j) m.face_uvs.add(int(corners[j].t - 1));
        for (size_t j = starts[i]; all_n && j < starts[i + 1]; ++j) m.face_normals.add(int(corners[j].n - 1));
        m.face_uvs.end_face();
        m.face_normals.end_face();
    }
    if (!m.material_names.empty()) m.face_material = std::move(face_material);
    return m;
}

}  // namespace avis
