// SVG output of a line drawing (see hidden_lines.hpp): one layer group per kind of stroke, the
// vpype/Inkscape convention, paths of polylines without fills.
#include "core/exact/hidden_lines.hpp"

#include "core/io/image.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace avis {

namespace {

void put_num(std::string& s, double v, int precision) {
    char buf[64];
    if (v == 0) v = 0;  // no "-0"
    if (precision < 0) {
        const auto r = std::to_chars(buf, buf + sizeof buf, v);
        s.append(buf, r.ptr);
        return;
    }
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, precision);
    char* e = r.ptr;
    if (precision > 0) {  // trailing zeros and a trailing point dropped
        while (e > buf && e[-1] == '0') --e;
        if (e > buf && e[-1] == '.') --e;
    }
    std::string t(buf, e);
    if (t == "-0") t = "0";
    s += t;
}

void layer(std::string& s, const LineDrawing& d, const LineStyle& st, bool visible) {
    char head[512];
    const double w = visible ? st.stroke_width : 0.5 * st.stroke_width;
    std::string ws;
    put_num(ws, w, -1);
    std::string dash1, dash2;
    put_num(dash1, 4 * st.stroke_width, -1);
    put_num(dash2, 3 * st.stroke_width, -1);
    std::snprintf(head, sizeof head,
                  "<g id=\"layer%d\" inkscape:groupmode=\"layer\" inkscape:label=\"%s\" fill=\"none\" stroke=\"%s\" "
                  "stroke-width=\"%s\" stroke-linecap=\"round\" stroke-linejoin=\"round\"%s>\n",
                  visible ? 1 : 2, visible ? "visible" : "hidden", visible ? "#000000" : "#808080", ws.c_str(),
                  visible ? "" : (" stroke-dasharray=\"" + dash1 + " " + dash2 + "\"").c_str());
    s += head;
    for (const Stroke& k : d.strokes) {
        if (k.visible != visible || k.points.size() < 2) continue;
        s += "<path data-ids=\"";
        for (size_t i = 0; i < k.ids.size(); ++i) {
            if (i) s += ' ';
            s += std::to_string(k.ids[i]);
        }
        s += "\" d=\"M";
        for (size_t i = 0; i < k.points.size(); ++i) {
            if (i == 1) s += 'L';
            else if (i > 1) s += ' ';
            put_num(s, k.points[i].x, st.precision);
            s += ' ';
            put_num(s, k.points[i].y, st.precision);
        }
        s += "\"/>\n";
    }
    s += "</g>\n";
}

}  // namespace

std::string encode_lines_svg(const LineDrawing& d, const LineStyle& st) {
    std::string s;
    s += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    s += "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" width=\"" +
         std::to_string(d.width) + "\" height=\"" + std::to_string(d.height) + "\" viewBox=\"0 0 " +
         std::to_string(d.width) + " " + std::to_string(d.height) + "\">\n";
    bool hidden = false;
    for (const Stroke& k : d.strokes) hidden |= !k.visible;
    if (hidden) layer(s, d, st, false);  // under the visible lines
    layer(s, d, st, true);
    s += "</svg>\n";
    return s;
}

Status write_lines_svg(const std::string& path, const LineDrawing& d, const LineStyle& st) {
    return write_file_atomic(path, encode_lines_svg(d, st));
}

}  // namespace avis
