// The entry point of shadowvol/: option checks and the choice of method.
#include "shadowvol/shadowvol.hpp"

#include "shadowvol/shadow_map.hpp"
#include "shadowvol/volume_shadows.hpp"

#include <cmath>
#include <string>

namespace avis {

Result<ShadowsPtr> make_shadows(const RenderContext& ctx, const ShadowOptions& opt, Stats& stats) {
    if (opt.method == ShadowMethod::none) return ShadowsPtr{};
    const size_t n = ctx.lights().size();
    if (n > size_t(kMaxShadowLights))
        return Error{"", 0, "shadows: " + std::to_string(n) + " lights, at most " + std::to_string(kMaxShadowLights) +
                                " can cast shadows"};
    if (opt.method == ShadowMethod::volume) return ShadowsPtr(std::make_shared<shadow::VolumeShadows>(ctx, stats));
    if (opt.method == ShadowMethod::object)
        return Error{"", 0, "shadows: object-space shadows are built by the BSP's shadow fragments, not here"};
    if (!(opt.map_size >= 1 && opt.map_size <= 16384))
        return Error{"", 0, "--shadow-map-size " + std::to_string(opt.map_size) + ": expected 1..16384"};
    if (!(std::isfinite(opt.bias) && opt.bias >= 0))
        return Error{"", 0, "--shadow-bias: expected a finite value >= 0"};
    return ShadowsPtr(std::make_shared<shadow::ShadowMap>(ctx, opt, stats));
}

}  // namespace avis
