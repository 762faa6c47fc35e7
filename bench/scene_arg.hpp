// A benchmark's scene argument: a mesh or scene file, or gen:KIND:N, a scene of core/generators
// (e.g. gen:icosphere:5, gen:bumpy:1000000). Errors (a malformed gen:, an unknown kind, no
// facets) name the argument.
#pragma once

#include "core/generators.hpp"
#include "core/io/io.hpp"

#include <cstdlib>
#include <string>

namespace avis::bench {

inline Result<Scene> scene_arg(const std::string& arg) {
    Result<Scene> scene = Error{arg, 0, "no scene"};
    if (arg.rfind("gen:", 0) == 0) {
        const size_t colon = arg.find(':', 4);
        char* end = nullptr;
        const long n = colon == std::string::npos ? -1 : std::strtol(arg.c_str() + colon + 1, &end, 10);
        if (n < 0 || n > (1L << 30) || end == arg.c_str() + colon + 1 || *end != '\0')
            return Error{arg, 0, "expected gen:KIND:N (N a count)"};
        scene = gen::generate(arg.substr(4, colon - 4), int(n)).scene;
    } else {
        scene = load_input(arg);
    }
    if (scene && scene->facets.empty()) return Error{arg, 0, "no facets (an unknown generator kind, or an empty scene)"};
    return scene;
}

}  // namespace avis::bench
