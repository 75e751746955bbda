#include "core/media/delta_eddington.h"

#include <variant>

namespace pivol {

std::optional<Medium> delta_eddington(const Medium& medium) {
    const auto* hg = std::get_if<HenyeyGreensteinPhase>(&medium.phase().kind());
    if (!hg || !(hg->g > 0.0)) return std::nullopt;
    const double f = hg->g * hg->g;
    const Coefficients unit{medium.unit().sigma_a, medium.unit().sigma_s * (1.0 - f)};
    return medium.with(PhaseFunction(HenyeyGreensteinPhase{(hg->g - f) / (1.0 - f)}), unit);
}

}  // namespace pivol
