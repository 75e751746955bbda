// NFOR's passes (Bitterli et al. 2016, section 5).
#include "core/denoise/nfor.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/base/number_text.h"
#include "core/denoise/first_order_regression.h"

namespace pivol {

namespace {

// The paper's parameters (section 5.2-5.4): patches of radius 3, windows of radius 9, the two
// regression bandwidths, and the smoothing of the error and selection maps.
constexpr int k_patch_radius = 3, k_window_radius = 9;
constexpr float k_bandwidths[2] = {0.5f, 1.0f};
constexpr NlMeansWindow k_map_smoothing{1, 9, 1.0f};
// The stride of each bandwidth's first-pass windows. The wide one's estimates, chosen where the
// image is smooth and only an input to the second pass (which regresses around every pixel),
// come from windows around every second pixel in x and y (each pixel still lies in about 90): a
// quarter of the windows for the same error. The narrow one's, chosen along edges, keep every
// pixel's window: sparser, they moved the mean of small edge-dominated images (BENCHMARKS.md,
// "Denoising: a sparser wide pass, one filter for both maps, shared distances").
constexpr int k_first_pass_strides[2] = {1, 2};

template <typename PerValue>
Planes combine(const Planes& a, PerValue&& f) {
    Planes out(a.width, a.height, a.channels);
    for (size_t i = 0; i < a.values.size(); ++i) out.values[i] = f(i);
    return out;
}

struct HalfEstimates {
    Planes even, odd;  // each half regressed with weights from the other
    Planes error;      // the estimated squared error of their mean, before smoothing
};

// a's channels then b's, per pixel.
Planes side_by_side(const Planes& a, const Planes& b) {
    Planes out(a.width, a.height, a.channels + b.channels);
    for (size_t p = 0; p < size_t(a.width) * a.height; ++p) {
        std::copy_n(&a.values[p * a.channels], a.channels, &out.values[p * out.channels]);
        std::copy_n(&b.values[p * b.channels], b.channels, &out.values[p * out.channels + a.channels]);
    }
    return out;
}

// Each half's error against the other, whose noise is independent of it, less that noise, and
// less the halves' own disagreement (section 5.3).
Planes estimated_error(const DenoiserInput& in, const Planes& even, const Planes& odd) {
    return combine(in.even, [&](size_t i) {
        const float e = in.odd.values[i] - even.values[i], o = in.even.values[i] - odd.values[i];
        const float residual = 0.25f * (even.values[i] - odd.values[i]) * (even.values[i] - odd.values[i]);
        return 0.5f * ((e * e - in.odd_variance.values[i]) + (o * o - in.even_variance.values[i])) - residual;
    });
}

// The first pass: each half regressed at both bandwidths with weights from the other half,
// whose NL-means distances the two bandwidths share.
std::array<HalfEstimates, 2> regress_halves(const DenoiserInput& in) {
    const std::vector<RegressionPass> passes = {{k_bandwidths[0], k_first_pass_strides[0]},
                                                {k_bandwidths[1], k_first_pass_strides[1]}};
    std::vector<Planes> even = collaborative_regressions(in.even, in.odd, in.odd_variance, in.features, k_patch_radius,
                                                         k_window_radius, passes);
    std::vector<Planes> odd = collaborative_regressions(in.odd, in.even, in.even_variance, in.features, k_patch_radius,
                                                        k_window_radius, passes);
    std::array<HalfEstimates, 2> h;
    for (size_t b = 0; b < 2; ++b) {
        h[b].error = estimated_error(in, even[b], odd[b]);
        h[b].even = std::move(even[b]);
        h[b].odd = std::move(odd[b]);
    }
    return h;
}

}  // namespace

Planes nfor_denoise(const DenoiserInput& in) {
    const Planes mean = combine(in.even, [&](size_t i) { return 0.5f * (in.even.values[i] + in.odd.values[i]); });
    const Planes mean_variance =
        combine(in.even, [&](size_t i) { return 0.25f * (in.even_variance.values[i] + in.odd_variance.values[i]); });
    const auto [narrow, wide] = regress_halves(in);
    // Both error maps smoothed in one filter: its weights (the guide's) serve both.
    const Planes errors = nl_means_filter(side_by_side(narrow.error, wide.error), mean, mean_variance, k_map_smoothing);
    const Planes choice =
        nl_means_filter(combine(mean,
                                [&](size_t i) {
                                    const size_t p = i / 3, c = i % 3;
                                    return errors.values[p * 6 + c] < errors.values[p * 6 + 3 + c] ? 0.0f : 1.0f;
                                }),
                        mean, mean_variance, k_map_smoothing);
    auto blend = [&](const Planes& a, const Planes& b) {
        return combine(a, [&](size_t i) { return a.values[i] + choice.values[i] * (b.values[i] - a.values[i]); });
    };
    const Planes even = blend(narrow.even, wide.even), odd = blend(narrow.odd, wide.odd);
    // Second pass: the blended halves' mean, with their disagreement as its variance.
    const Planes both = combine(even, [&](size_t i) { return 0.5f * (even.values[i] + odd.values[i]); });
    const Planes both_variance = combine(even, [&](size_t i) {
        const float d = even.values[i] - odd.values[i];
        return 0.25f * d * d;
    });
    Planes result = collaborative_regression(both, both, both_variance, in.features,
                                             {k_patch_radius, k_window_radius, k_bandwidths[1]}, 1);
    for (size_t i = 0; i < result.values.size(); ++i)
        result.values[i] = std::isfinite(result.values[i]) ? std::max(result.values[i], 0.0f) : mean.values[i];
    return result;
}

std::string nfor_description() {
    return "NFOR (Bitterli et al. 2016) without feature prefiltering: patch radius " + std::to_string(k_patch_radius) +
           ", window radius " + std::to_string(k_window_radius) + ", bandwidths " + number_text(k_bandwidths[0]) +
           " and " + number_text(k_bandwidths[1]) + " (the first pass's windows at strides of " +
           std::to_string(k_first_pass_strides[0]) + " and " + std::to_string(k_first_pass_strides[1]) +
           " pixels), error maps smoothed with NL-means (patch " + std::to_string(k_map_smoothing.patch_radius) +
           ", window " + std::to_string(k_map_smoothing.search_radius) + ", k " + number_text(k_map_smoothing.k) + ")";
}

}  // namespace pivol
