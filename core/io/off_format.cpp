// OFF reader (Geomview's Object File Format, ASCII): [ST][C][N]OFF, counts "V F E", V vertex
// lines "x y z [nx ny nz] [colour] [s t]", F face lines "n i0 .. i(n-1) [colour]". '#' starts a
// comment anywhere. OpenMesh's own OFF reader reads coordinates as float and does not skip
// comments, so avis parses OFF itself, with a precise error for each kind of malformed input.
#include "core/io/io.hpp"
#include "core/io/mesh_soup.hpp"
#include "core/io/internal/text_scan.hpp"

namespace avis {

Result<MeshSoup> parse_off(const std::string& path, std::string_view text) {
    auto fail = [&](int line, std::string msg) { return Error{path, line, std::move(msg)}; };
    TextScanner sc(text);
    std::string_view tok;
    if (!sc.next(tok)) return fail(0, "empty file: expected an OFF header");
    const int header_line = sc.line();
    std::string_view kw = tok;
    bool has_st = false, has_n = false;
    if (kw.substr(0, 2) == "ST") { has_st = true; kw.remove_prefix(2); }
    if (kw.substr(0, 1) == "C") kw.remove_prefix(1);
    if (kw.substr(0, 1) == "N") { has_n = true; kw.remove_prefix(1); }
    if (kw != "OFF") {
        if (kw == "4OFF" || kw == "nOFF") return fail(header_line, "unsupported OFF variant " + quoted(tok));
        return fail(header_line, "not an OFF file: expected 'OFF' header, found " + quoted(tok));
    }
    // Counts may follow on the header line or on the next one; "OFF BINARY" is not supported.
    int64_t counts[3] = {0, 0, 0};
    int counts_line = header_line;
    for (int i = 0; i < 3; ++i) {
        if (!sc.next(tok)) {
            if (i == 2) break;  // the edge count is optional at the very end of an empty mesh
            return fail(sc.cur_line(), "truncated header: expected vertex, face and edge counts");
        }
        if (i == 0 && tok == "BINARY") return fail(sc.line(), "binary OFF is not supported");
        if (i == 0) counts_line = sc.line();
        if (!parse_int(tok, counts[i]) || counts[i] < 0)
            return fail(sc.line(), "bad count " + quoted(tok) + " in the OFF header");
    }
    const int64_t nv = counts[0], nf = counts[1];
    // Each vertex needs at least "0 0 0\n" (6 bytes), each face at least "1 0\n" (4 bytes).
    const uint64_t left = sc.remaining();
    if (uint64_t(nv) > kMaxElements || uint64_t(nf) > kMaxElements)
        return fail(counts_line, "header counts " + std::to_string(nv) + " vertices, " + std::to_string(nf) +
                                     " faces exceed the limit of " + std::to_string(kMaxElements));
    if (uint64_t(nv) * 6 + uint64_t(nf) * 4 > left + 2)
        return fail(counts_line, "header declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                                     " faces, more than the " + std::to_string(text.size()) +
                                     " bytes of the file can hold (truncated?)");
    sc.skip_line();

    MeshSoup m;
    reserve_huge(m.points, size_t(nv));
    if (has_n) m.normals.reserve(size_t(nv));
    if (has_st) m.uvs.reserve(size_t(nv));
    std::vector<double> rest;
    for (int64_t i = 0; i < nv; ++i) {
        double c[3];
        for (int k = 0; k < 3; ++k) {
            const int got = sc.number(c[k], tok, k == 0);
            if (got == 0) {
                if (k == 0 && sc.at_end())
                    return fail(sc.cur_line(), "truncated: expected " + std::to_string(nv) + " vertices, found " +
                                                   std::to_string(i));
                return fail(sc.cur_line(), "vertex " + std::to_string(i) + ": expected 3 coordinates, found " +
                                               std::to_string(k));
            }
            if (got < 0) return fail(sc.line(), "vertex " + std::to_string(i) + ": bad coordinate " + quoted(tok));
            if (!std::isfinite(c[k]))
                return fail(sc.line(), "vertex " + std::to_string(i) + ": coordinate " + quoted(tok) + " is not finite");
        }
        const int vline = sc.line();
        m.points.emplace_back(c[0], c[1], c[2]);
        // The rest of the line: [normal] [colour] [texcoord].
        rest.clear();
        for (double x; int got = sc.number(x, tok, false);) {
            if (got < 0) return fail(sc.line(), "vertex " + std::to_string(i) + ": bad number " + quoted(tok));
            rest.push_back(x);
        }
        if (has_n) {
            if (rest.size() < 3) return fail(vline, "vertex " + std::to_string(i) + ": NOFF vertex without a normal");
            m.normals.emplace_back(rest[0], rest[1], rest[2]);
        }
        if (has_st) {
            if (rest.size() < (has_n ? 5u : 2u))
                return fail(vline, "vertex " + std::to_string(i) + ": STOFF vertex without texture coordinates");
            m.uvs.emplace_back(rest[rest.size() - 2], rest[rest.size() - 1]);
        }
        sc.skip_line();
    }

    // Corners: a guess from the bytes left (a triangle line takes at least 8), capped by the count.
    m.faces.reserve(size_t(nf), std::min<size_t>(size_t(nf) * 3, sc.remaining() / 2 + 1));
    for (int64_t f = 0; f < nf; ++f) {
        int64_t n;
        const int got = sc.number(n, tok, true);
        if (got == 0)
            return fail(sc.cur_line(), "truncated: expected " + std::to_string(nf) + " faces, found " + std::to_string(f));
        if (got < 0 || n < 0)
            return fail(sc.line(), "face " + std::to_string(f) + ": bad vertex count " + quoted(tok));
        if (uint64_t(n) * 2 > sc.remaining() + 1)
            return fail(sc.line(), "face " + std::to_string(f) + ": vertex count " + std::to_string(n) +
                                       " exceeds what is left of the file");
        for (int64_t k = 0; k < n; ++k) {
            int64_t idx;
            const int g = sc.number(idx, tok, false);
            if (g == 0)
                return fail(sc.cur_line(), "face " + std::to_string(f) + " declares " + std::to_string(n) +
                                               " vertices but its line has " + std::to_string(k) + " indices");
            if (g < 0) return fail(sc.line(), "face " + std::to_string(f) + ": bad vertex index " + quoted(tok));
            if (idx < 0 || idx >= nv)
                return fail(sc.line(), "face " + std::to_string(f) + ": vertex index " + std::to_string(idx) +
                                           " out of range [0, " + std::to_string(nv) + ")");
            m.faces.add(int(idx));
        }
        m.faces.end_face();
        // The rest of the line is an optional colour: it must at least be numbers.
        for (double x; int g = sc.number(x, tok, false);)
            if (g < 0)
                return fail(sc.line(), "face " + std::to_string(f) + ": unexpected " + quoted(tok) +
                                           " after its vertex indices (count does not match?)");
        sc.skip_line();
        if (has_n) m.face_normals.push_back(m.faces[size_t(f)]);
        if (has_st) m.face_uvs.push_back(m.faces[size_t(f)]);
    }
    // More faces than the header declares: OpenMesh and CGAL read the declared ones; so does avis,
    // with a warning.
    if (!sc.at_end())
        m.warnings.push_back(path + ":" + std::to_string(sc.cur_line()) + ": content after the " + std::to_string(nf) +
                             " faces the header declares was ignored (face count does not match?)");
    return m;
}

}  // namespace avis
