// PLY reader (Turk's polygon file format): ASCII, binary_little_endian and binary_big_endian;
// the "vertex" element's x y z [nx ny nz] [u v | s t | texture_u texture_v] and the "face"
// element's vertex_indices (or vertex_index) list; every other element and property is read and
// skipped. OpenMesh's PLY reader stores float even for double properties and reports nothing
// precise on malformed input, so avis parses PLY itself.
#include "core/io/io.hpp"
#include "core/io/mesh_soup.hpp"
#include "core/io/internal/text_scan.hpp"

#include <bit>
#include <cstring>

namespace avis {
namespace {

enum class Type { none, i8, u8, i16, u16, i32, u32, f32, f64 };

Type type_of(std::string_view s) {
    if (s == "char" || s == "int8") return Type::i8;
    if (s == "uchar" || s == "uint8") return Type::u8;
    if (s == "short" || s == "int16") return Type::i16;
    if (s == "ushort" || s == "uint16") return Type::u16;
    if (s == "int" || s == "int32") return Type::i32;
    if (s == "uint" || s == "uint32") return Type::u32;
    if (s == "float" || s == "float32") return Type::f32;
    if (s == "double" || s == "float64") return Type::f64;
    return Type::none;
}

size_t size_of(Type t) {
    switch (t) {
        case Type::i8: case Type::u8: return 1;
        case Type::i16: case Type::u16: return 2;
        case Type::i32: case Type::u32: case Type::f32: return 4;
        case Type::f64: return 8;
        default: return 0;
    }
}

bool is_float(Type t) { return t == Type::f32 || t == Type::f64; }

struct Property {
    std::string name;
    Type type = Type::none, count_type = Type::none;  // count_type != none: a list
    bool list() const { return count_type != Type::none; }
};

struct Element {
    std::string name;
    uint64_t count = 0;
    std::vector<Property> props;
    int line = 0;
};

// Reads one value of the body, ASCII or binary; errors carry the line (ASCII) or byte offset.
class BodyReader {
public:
    BodyReader(std::string_view body, int first_line, int format, std::string path)
        : sc_(body, false), bin_(body), format_(format), path_(std::move(path)) {
        line_offset_ = first_line - 1;
    }

    bool ascii() const { return format_ == 0; }
    size_t remaining() const { return ascii() ? sc_.remaining() : bin_.size() - off_; }

    // Reads a value of type t into `out`; false with `err` set on failure. `what` names the value
    // in errors (element `name`, index `i`), built only then.
    bool read(Type t, double& out, Error& err, std::string_view name, uint64_t i) {
        auto what = [&] { return std::string(name) + " " + std::to_string(i); };
        if (ascii()) {
            std::string_view tok;
            int got;
            if (is_float(t)) {
                got = sc_.number(out, tok, true);
            } else {
                int64_t v = 0;
                got = sc_.number(v, tok, true);
                out = double(v);
            }
            if (got == 0) {
                err = Error{path_, sc_.cur_line() + line_offset_, "truncated: file ends while reading " + what()};
                return false;
            }
            if (got < 0) {
                err = Error{path_, sc_.line() + line_offset_,
                            what() + (is_float(t) ? ": bad number " : ": bad integer ") + quoted(tok)};
                return false;
            }
            return true;
        }
        const size_t n = size_of(t);
        if (bin_.size() - off_ < n) {
            err = Error{path_, 0, "truncated: file ends at byte " + std::to_string(bin_.size()) + " while reading " + what()};
            return false;
        }
        unsigned char b[8];
        std::memcpy(b, bin_.data() + off_, n);
        off_ += n;
        const bool big = format_ == 2;
        if ((std::endian::native == std::endian::big) != big)
            for (size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
        switch (t) {
            case Type::i8: { int8_t v; std::memcpy(&v, b, 1); out = v; break; }
            case Type::u8: { uint8_t v; std::memcpy(&v, b, 1); out = v; break; }
            case Type::i16: { int16_t v; std::memcpy(&v, b, 2); out = v; break; }
            case Type::u16: { uint16_t v; std::memcpy(&v, b, 2); out = v; break; }
            case Type::i32: { int32_t v; std::memcpy(&v, b, 4); out = v; break; }
            case Type::u32: { uint32_t v; std::memcpy(&v, b, 4); out = v; break; }
            case Type::f32: { float v; std::memcpy(&v, b, 4); out = v; break; }
            case Type::f64: { double v; std::memcpy(&v, b, 8); out = v; break; }
            default: out = 0;
        }
        return true;
    }
    int line() const { return ascii() ? sc_.line() + line_offset_ : 0; }
    std::string where() const { return ascii() ? std::string() : " (byte " + std::to_string(off_) + ")"; }
    bool at_end() { return ascii() ? sc_.at_end() : off_ == bin_.size(); }

private:
    TextScanner sc_;
    std::string_view bin_;
    size_t off_ = 0;
    int format_;  // 0 ascii, 1 little endian, 2 big endian
    int line_offset_ = 0;
    std::string path_;
};

}  // namespace

Result<MeshSoup> parse_ply(const std::string& path, std::string_view data) {
    auto fail = [&](int line, std::string msg) { return Error{path, line, std::move(msg)}; };
    // --- header
    if (data.substr(0, 3) != "ply") return fail(1, "not a PLY file: missing 'ply' magic");
    const size_t end = data.find("end_header");
    if (end == std::string_view::npos) return fail(0, "truncated or bad PLY header: no 'end_header'");
    size_t body = data.find('\n', end);
    body = body == std::string_view::npos ? data.size() : body + 1;
    int format = -1;
    std::vector<Element> elements;
    TextScanner hs(data.substr(0, end + 10), false);
    std::string_view tok;
    hs.next(tok);  // "ply"
    hs.skip_line();
    while (hs.next(tok)) {
        const int line = hs.line();
        if (tok == "end_header") break;
        if (tok == "comment" || tok == "obj_info") {
        } else if (tok == "format") {
            std::string_view f, v;
            hs.next_on_line(f);
            hs.next_on_line(v);
            if (f == "ascii") format = 0;
            else if (f == "binary_little_endian") format = 1;
            else if (f == "binary_big_endian") format = 2;
            else return fail(line, "unknown PLY format " + quoted(f));
            if (v != "1.0") return fail(line, "unsupported PLY version " + quoted(v));
        } else if (tok == "element") {
            Element e;
            std::string_view name, count;
            int64_t c = -1;
            if (!hs.next_on_line(name) || !hs.next_on_line(count) || !parse_int(count, c) || c < 0)
                return fail(line, "bad element line (expected 'element NAME COUNT')");
            if (uint64_t(c) > kMaxElements)
                return fail(line, "element '" + std::string(name) + "' count " + std::to_string(c) +
                                      " exceeds the limit of " + std::to_string(kMaxElements));
            e.name = name;
            e.count = uint64_t(c);
            e.line = line;
            elements.push_back(std::move(e));
        } else if (tok == "property") {
            if (elements.empty()) return fail(line, "property before any element");
            Property p;
            std::string_view t1, t2, t3;
            if (!hs.next_on_line(t1)) return fail(line, "bad property line");
            if (t1 == "list") {
                if (!hs.next_on_line(t2) || !hs.next_on_line(t3) || !hs.next_on_line(tok))
                    return fail(line, "bad list property (expected 'property list COUNT_TYPE TYPE NAME')");
                p.count_type = type_of(t2);
                p.type = type_of(t3);
                if (p.count_type == Type::none || is_float(p.count_type) || p.type == Type::none)
                    return fail(line, "bad list property types " + quoted(t2) + " " + quoted(t3));
            } else {
                if (!hs.next_on_line(tok)) return fail(line, "bad property line (expected 'property TYPE NAME')");
                p.type = type_of(t1);
                if (p.type == Type::none) return fail(line, "unknown property type " + quoted(t1));
            }
            p.name = tok;
            elements.back().props.push_back(std::move(p));
        } else {
            return fail(line, "unexpected " + quoted(tok) + " in PLY header");
        }
        hs.skip_line();
    }
    if (format < 0) return fail(0, "PLY header without a 'format' line");
    int body_line = 1;
    for (size_t i = 0; i < body; ++i) body_line += data[i] == '\n';

    // --- plausibility of the counts before anything is reserved
    uint64_t need = 0;
    for (const Element& e : elements) {
        uint64_t per = 0;
        for (const Property& p : e.props) per += format == 0 ? 2 : (p.list() ? size_of(p.count_type) : size_of(p.type));
        if (per == 0) continue;
        if (e.count > (data.size() - body) / per + 1 || (need += e.count * per) > data.size() - body + 2)
            return fail(e.line, "header declares " + std::to_string(e.count) + " " + e.name +
                                    " elements, more than the " + std::to_string(data.size()) +
                                    " bytes of the file can hold (truncated?)");
    }

    // --- body
    MeshSoup m;
    BodyReader r(data.substr(body), body_line, format, path);
    Error err;
    uint64_t nv = 0;
    bool have_vertex = false;
    for (const Element& e : elements) {
        const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
        int ix = -1, iy = -1, iz = -1, inx = -1, iny = -1, inz = -1, iu = -1, iv = -1, ilist = -1;
        for (int k = 0; k < int(e.props.size()); ++k) {
            const std::string& n = e.props[size_t(k)].name;
            const bool list = e.props[size_t(k)].list();
            if (is_vertex && !list) {
                if (n == "x") ix = k; else if (n == "y") iy = k; else if (n == "z") iz = k;
                else if (n == "nx") inx = k; else if (n == "ny") iny = k; else if (n == "nz") inz = k;
                else if (n == "u" || n == "s" || n == "texture_u" || n == "texture_s") iu = k;
                else if (n == "v" || n == "t" || n == "texture_v" || n == "texture_t") iv = k;
            }
            if (is_face && list && (n == "vertex_indices" || n == "vertex_index")) ilist = k;
        }
        if (is_vertex) {
            if (ix < 0 || iy < 0 || iz < 0) return fail(e.line, "vertex element without x, y and z properties");
            have_vertex = true;
            nv = e.count;
            reserve_huge(m.points, size_t(e.count));
        }
        if (is_face) {
            if (ilist < 0) return fail(e.line, "face element without a vertex_indices list");
            if (!have_vertex) return fail(e.line, "face element before the vertex element");
            m.faces.reserve(size_t(e.count), 3 * size_t(e.count));
        }
        // An element without properties has no bytes to read, whatever its count (fuzz: a binary
        // file declaring 43,539,800 of them spent its time naming each one).
        if (e.props.empty()) continue;
        const bool normals = is_vertex && inx >= 0 && iny >= 0 && inz >= 0;
        const bool uvs = is_vertex && iu >= 0 && iv >= 0;
        std::vector<double> vals(e.props.size());
        auto what = [&](uint64_t i) { return e.name + " " + std::to_string(i); };
        for (uint64_t i = 0; i < e.count; ++i) {
            for (size_t k = 0; k < e.props.size(); ++k) {
                const Property& p = e.props[k];
                if (!p.list()) {
                    if (!r.read(p.type, vals[k], err, e.name, i)) return err;
                    continue;
                }
                double cnt;
                if (!r.read(p.count_type, cnt, err, e.name, i)) return err;
                if (cnt < 0) return fail(r.line(), what(i) + ": negative list length" + r.where());
                const uint64_t n = uint64_t(cnt);
                if (n > r.remaining() / (format == 0 ? 2 : size_of(p.type)) + 1)
                    return fail(r.line(), what(i) + ": list length " + std::to_string(n) + " exceeds what is left of the file" +
                                              r.where());
                for (uint64_t j = 0; j < n; ++j) {
                    double x;
                    if (!r.read(p.type, x, err, e.name, i)) return err;
                    if (int(k) != ilist) continue;
                    if (is_float(p.type)) return fail(r.line(), what(i) + ": vertex indices must be integers" + r.where());
                    if (x < 0 || x >= double(nv))
                        return fail(r.line(), what(i) + ": vertex index " + std::to_string(int64_t(x)) + " out of range [0, " +
                                                  std::to_string(nv) + ")" + r.where());
                    m.faces.add(int(x));
                }
            }
            if (is_vertex) {
                const Vec3 p(vals[size_t(ix)], vals[size_t(iy)], vals[size_t(iz)]);
                if (!finite(p)) return fail(r.line(), what(i) + ": coordinate is not finite" + r.where());
                m.points.push_back(p);
                if (normals) m.normals.emplace_back(vals[size_t(inx)], vals[size_t(iny)], vals[size_t(inz)]);
                if (uvs) m.uvs.emplace_back(vals[size_t(iu)], vals[size_t(iv)]);
            }
            if (is_face) {
                m.faces.end_face();
                const std::span<const int> face = m.faces[m.faces.size() - 1];
                if (normals || !m.normals.empty()) m.face_normals.push_back(face);
                if (!m.uvs.empty()) m.face_uvs.push_back(face);
            }
        }
    }
    if (!r.at_end())
        m.warnings.push_back(path + (format == 0 ? ":" + std::to_string(r.line() + 1) : std::string()) + ": " +
                             std::to_string(r.remaining()) + " bytes after the elements the header declares were ignored");
    return m;
}

}  // namespace avis
