// The one check every image reader makes once it knows the size from the header and before it
// allocates the pixels: a damaged header may claim any size.
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>

#include "core/base/memory_budget.h"

namespace pivol {

// Throws std::runtime_error "the image of W x H texels needs ..." when the pixels do not fit.
inline void check_image_fits(uint64_t width, uint64_t height, uint64_t bytes_per_texel) {
    if (const auto why = memory_shortfall(width * height * bytes_per_texel))
        throw std::runtime_error("the image of " + std::to_string(width) + " x " + std::to_string(height) + " texels " +
                                 *why);
}

}  // namespace pivol
