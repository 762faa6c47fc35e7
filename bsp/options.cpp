// The partition heuristics of Fuchs, Kedem & Naylor 1980 (section 4: "the best of K random
// candidates by fewest splits") and their usual companions, named for --bsp-heuristic.
#include "bsp/bsp.hpp"

#include <charconv>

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
        const std::string k = s.substr(colon + 1);
        int v = 0;
        auto [end, ec] = std::from_chars(k.data(), k.data() + k.size(), v);
        if (ec != std::errc() || end != k.data() + k.size() || v < 1 || v > 1000000)
            return Error{"", 0, "BSP heuristic '" + s + "': K must be an integer >= 1"};
        o.k = v;
    }
    return o;
}

std::string BspOptions::str() const {
    switch (heuristic) {
        case Heuristic::first: return "first";
        case Heuristic::random: return "random";
        case Heuristic::minsplit: return "minsplit:" + std::to_string(k);
        case Heuristic::balanced: return "balanced:" + std::to_string(k);
    }
    return "?";
}

}  // namespace avis
