// Image error metrics.
#include "apps/metrics.h"

#include <cmath>
#include <stdexcept>

namespace pivol {

ImageMetrics compare_images(const std::vector<float>& x, const std::vector<float>& r, double epsilon) {
    if (x.size() != r.size() || x.empty() || x.size() % 3 != 0)
        throw std::invalid_argument("images differ in size (or are empty)");
    ImageMetrics m;
    m.epsilon = epsilon;
    const size_t n = x.size();
    for (size_t i = 0; i < n; ++i) {
        const double d = double(x[i]) - double(r[i]);
        m.mse += d * d;
        m.mae += std::abs(d);
        m.rel_mse += d * d / ((r[i] + epsilon) * (r[i] + epsilon));
        m.mean_bias[int(i % 3)] += d;
    }
    m.mse /= double(n);
    m.mae /= double(n);
    m.rel_mse /= double(n);
    m.mean_bias = m.mean_bias * (3.0 / double(n));
    m.rmse = std::sqrt(m.mse);
    return m;
}

ReferenceNoise reference_noise(const std::vector<float>& r, const std::vector<float>& variance, double epsilon) {
    if (r.size() != variance.size() || r.empty()) throw std::invalid_argument("variance and image differ in size");
    ReferenceNoise n;
    for (size_t i = 0; i < r.size(); ++i) {
        n.mse += variance[i];
        n.rel_mse += variance[i] / ((r[i] + epsilon) * (r[i] + epsilon));
    }
    n.mse /= double(r.size());
    n.rel_mse /= double(r.size());
    return n;
}

RGB channel_means(const std::vector<float>& rgb) {
    RGB sum(0.0);
    for (size_t i = 0; i < rgb.size(); ++i) sum[int(i % 3)] += rgb[i];
    return rgb.empty() ? sum : sum * (3.0 / double(rgb.size()));
}

}  // namespace pivol
