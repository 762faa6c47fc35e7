// The partition heuristics of Fuchs, Kedem & Naylor 1980 (section 4: "the best of K random
// candidates by fewest splits") and their usual companions, named for --bsp-heuristic.
#include "bsp/bsp.hpp"

#include <charconv>
#include <cstdio>
#include <cstdlib>

namespace avis {

Result<BspOptions> BspOptions::parse(const std::string& s) {
    BspOptions o;
    const size_t colon = s.find(':');
    const std::string name = s.substr(0, colon);
    if (name == "first") o.heuristic = Heuristic::first;
    else if (name == "random") o.heuristic = Heuristic::random;
    else if (name == "minsplit") o.heuristic = Heuristic::minsplit;
    else if (name == "balanced") o.heuristic = Heuristic::balanced;
    else return Error{"", 0, "unknown BSP heuristic '" + s + "' (first, random, minsplit:K, balanced[:K])"};
    if (colon != std::string::npos) {
        if (o.heuristic == Heuristic::first || o.heuristic == Heuristic::random)
            return Error{"", 0, "BSP heuristic '" + name + "' takes no parameter"};
        std::string k = s.substr(colon + 1), w;
        if (const size_t c2 = k.find(':'); c2 != std::string::npos) {
            if (o.heuristic != Heuristic::balanced) return Error{"", 0, "BSP heuristic '" + s + "': only balanced takes a weight"};
            w = k.substr(c2 + 1);
            k = k.substr(0, c2);
        }
        int v = 0;
        auto [end, ec] = std::from_chars(k.data(), k.data() + k.size(), v);
        if (ec != std::errc() || end != k.data() + k.size() || v < 1 || v > 1000000)
            return Error{"", 0, "BSP heuristic '" + s + "': K must be an integer >= 1"};
        o.k = v;
        if (!w.empty()) {
            char* e = nullptr;
            o.weight = std::strtod(w.c_str(), &e);
            if (e != w.c_str() + w.size() || !(o.weight >= 0) || o.weight > 1e9)
                return Error{"", 0, "BSP heuristic '" + s + "': W must be a number >= 0"};
        }
    }
    return o;
}

std::string BspOptions::str() const {
    switch (heuristic) {
        case Heuristic::first: return "first";
        case Heuristic::random: return "random";
        case Heuristic::minsplit: return "minsplit:" + std::to_string(k);
        case Heuristic::balanced: {
            char w[32];
            std::snprintf(w, sizeof w, "%g", weight);
            return "balanced:" + std::to_string(k) + ":" + w;
        }
    }
    return "?";
}

}  // namespace avis
