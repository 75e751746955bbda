// Sample index ranges [first, end) of every pixel: what `render --samples A:B` renders and what
// an image header's `pivol:samples` records ("0:64", or "0:16,32:64" for a merge of parts), so
// that `pivol merge` can check that parts are disjoint.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace pivol {

struct SampleRange {
    uint32_t first = 0, end = 0;
    bool operator<(const SampleRange& o) const { return first < o.first; }
};

// "A:B" with 0 <= A < B <= 2^24, comma-separated for several; nullopt when malformed.
std::optional<std::vector<SampleRange>> parse_sample_ranges(const std::string& text);
std::string sample_ranges_text(const std::vector<SampleRange>& ranges);

}  // namespace pivol
