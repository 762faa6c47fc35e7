// PDF output of a line drawing through cairo (compiled with AVIS_HAVE_CAIRO when the build found
// libcairo2-dev; without it write_lines_pdf says so). The page is width x height points, one point
// per pixel; the document is built in memory and written atomically.
#include "core/exact/hidden_lines.hpp"

#include "core/io/image.hpp"

#ifdef AVIS_HAVE_CAIRO
#include <cairo-pdf.h>
#include <cairo.h>
#endif

namespace avis {

#ifdef AVIS_HAVE_CAIRO
namespace {
cairo_status_t append(void* closure, const unsigned char* data, unsigned int length) {
    static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
    return CAIRO_STATUS_SUCCESS;
}
}  // namespace

bool lines_pdf_available() { return true; }

Status write_lines_pdf(const std::string& path, const LineDrawing& d, const LineStyle& st) {
    std::string bytes;
    cairo_surface_t* surface = cairo_pdf_surface_create_for_stream(append, &bytes, d.width, d.height);
    cairo_t* cr = cairo_create(surface);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    for (int layer = 0; layer < 2; ++layer) {
        const bool visible = layer == 1;  // hidden first, under the visible lines
        if (visible) {
            cairo_set_source_rgb(cr, 0, 0, 0);
            cairo_set_line_width(cr, st.stroke_width);
            cairo_set_dash(cr, nullptr, 0, 0);
        } else {
            const double dash[2] = {4 * st.stroke_width, 3 * st.stroke_width};
            cairo_set_source_rgb(cr, 0.5, 0.5, 0.5);
            cairo_set_line_width(cr, 0.5 * st.stroke_width);
            cairo_set_dash(cr, dash, 2, 0);
        }
        bool any = false;
        for (const Stroke& k : d.strokes) {
            if (k.visible != visible || k.points.size() < 2) continue;
            cairo_move_to(cr, k.points[0].x, k.points[0].y);
            for (size_t i = 1; i < k.points.size(); ++i) cairo_line_to(cr, k.points[i].x, k.points[i].y);
            any = true;
        }
        if (any) cairo_stroke(cr);
    }
    cairo_show_page(cr);
    const cairo_status_t cs = cairo_status(cr);
    cairo_destroy(cr);
    cairo_surface_finish(surface);
    const cairo_status_t ss = cairo_surface_status(surface);
    cairo_surface_destroy(surface);
    if (cs != CAIRO_STATUS_SUCCESS || ss != CAIRO_STATUS_SUCCESS)
        return Error{path, 0, std::string("cairo: ") + cairo_status_to_string(cs != CAIRO_STATUS_SUCCESS ? cs : ss)};
    return write_file_atomic(path, bytes);
}
#else
bool lines_pdf_available() { return false; }

Status write_lines_pdf(const std::string& path, const LineDrawing&, const LineStyle&) {
    return Error{path, 0, "PDF output needs cairo: this avis was built without it (install libcairo2-dev and reconfigure)"};
}
#endif

}  // namespace avis
