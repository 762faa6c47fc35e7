#include "core/shadow.hpp"

namespace avis {

Result<ShadowMethod> ShadowOptions::parse(const std::string& s) {
    if (s == "none") return ShadowMethod::none;
    if (s == "volume") return ShadowMethod::volume;
    if (s == "map") return ShadowMethod::map;
    return Error{"", 0, "--shadows '" + s + "': expected none, volume or map"};
}

}  // namespace avis
