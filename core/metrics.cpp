// Image error metrics.
#include "core/metrics.h"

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

}  // namespace pivol
