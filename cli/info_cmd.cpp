#include "cli/commands.hpp"

#include "core/io/io.hpp"

#include <cstdio>

namespace avis::cli {

int cmd_info(const std::string& input) {
    auto s = load_input(input);
    if (!s) return fail(s.error().what());
    const Scene& sc = *s;
    const SceneReport& r = sc.report;
    const Bounds b = sc.bounds();
    std::printf("file:                %s\n", input.c_str());
    std::printf("vertices:            %zu\n", r.input_vertices);
    std::printf("faces:               %zu\n", r.input_faces);
    std::printf("facets:              %zu\n", sc.facets.size());
    std::printf("rings:               %zu\n", r.rings);
    std::printf("non-planar:          %zu (triangulated into %zu pieces, ids kept)\n", r.non_planar, r.triangulated_pieces);
    std::printf("zero-area:           %zu\n", r.zero_area);
    std::printf("duplicate:           %zu\n", r.duplicate);
    std::printf("degenerate dropped:  %zu\n", r.degenerate_dropped);
    std::printf("objects:             %zu\n", sc.objects.size());
    std::printf("lights:              %zu\n", sc.lights.size());
    if (b.empty()) std::printf("bounding box:        empty\n");
    else std::printf("bounding box:        %s - %s\n", to_string(b.lo).c_str(), to_string(b.hi).c_str());
    for (const std::string& w : r.warnings) std::printf("warning:             %s\n", w.c_str());
    return 0;
}

}  // namespace avis::cli
