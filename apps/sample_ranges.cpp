// Sample ranges as text.
#include "apps/sample_ranges.h"

#include <sstream>

namespace pivol {

namespace {
constexpr long long k_max_samples = 1 << 24;

std::optional<long long> whole(const std::string& text) {
    if (text.empty() || text.size() > 9 || text.find_first_not_of("0123456789") != std::string::npos)
        return std::nullopt;
    return std::stoll(text);
}
}  // namespace

std::optional<std::vector<SampleRange>> parse_sample_ranges(const std::string& text) {
    std::vector<SampleRange> ranges;
    std::stringstream list(text);
    std::string item;
    while (std::getline(list, item, ',')) {
        const size_t colon = item.find(':');
        if (colon == std::string::npos) return std::nullopt;
        const auto first = whole(item.substr(0, colon)), end = whole(item.substr(colon + 1));
        if (!first || !end || !(*first < *end) || *end > k_max_samples) return std::nullopt;
        ranges.push_back({uint32_t(*first), uint32_t(*end)});
    }
    if (ranges.empty()) return std::nullopt;
    return ranges;
}

std::string sample_ranges_text(const std::vector<SampleRange>& ranges) {
    std::string text;
    for (const SampleRange& r : ranges)
        text += (text.empty() ? "" : ",") + std::to_string(r.first) + ":" + std::to_string(r.end);
    return text;
}

}  // namespace pivol
