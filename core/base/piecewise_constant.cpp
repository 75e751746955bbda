// Piecewise-constant distributions; see piecewise_constant.h.
#include "core/base/piecewise_constant.h"

#include <algorithm>
#include <numeric>

namespace pivol {

PiecewiseConstant1D::PiecewiseConstant1D(const std::vector<double>& weights)
    : m_cdf(weights.size() + 1, 0.0), m_total(std::accumulate(weights.begin(), weights.end(), 0.0)) {
    const size_t n = weights.size();
    for (size_t i = 0; i < n; ++i) m_cdf[i + 1] = m_cdf[i] + (m_total > 0.0 ? weights[i] : 1.0);
    const double sum = m_cdf[n];
    for (double& c : m_cdf) c /= sum;
    m_cdf[n] = 1.0;  // exactly, whatever the rounding of the sum
}

PiecewiseConstant1D::Sample PiecewiseConstant1D::sample(double u) const {
    // The last cdf entry not above u, skipping cells of probability zero (equal entries).
    const auto it = std::upper_bound(m_cdf.begin(), m_cdf.end(), u);
    const int i = std::clamp(int(it - m_cdf.begin()) - 1, 0, size() - 1);
    const double p = probability(i);
    const double remapped = p > 0.0 ? (u - m_cdf[i]) / p : 0.0;
    return {i, p, std::clamp(remapped, 0.0, 1.0 - 0x1p-53)};
}

namespace {
std::vector<double> row_sums(const std::vector<double>& weights, int columns, int rows) {
    std::vector<double> sums(rows, 0.0);
    for (int y = 0; y < rows; ++y)
        for (int x = 0; x < columns; ++x) sums[y] += weights[size_t(y) * columns + x];
    return sums;
}
}  // namespace

PiecewiseConstant2D::PiecewiseConstant2D(const std::vector<double>& weights, int columns, int rows)
    : m_marginal(row_sums(weights, columns, rows)) {
    m_conditional.reserve(rows);
    for (int y = 0; y < rows; ++y)
        m_conditional.emplace_back(
            std::vector<double>(weights.begin() + size_t(y) * columns, weights.begin() + size_t(y + 1) * columns));
}

PiecewiseConstant2D::Sample PiecewiseConstant2D::sample(const Vec2& u) const {
    const PiecewiseConstant1D::Sample row = m_marginal.sample(u.y);
    const PiecewiseConstant1D::Sample column = m_conditional[row.index].sample(u.x);
    return {column.index, row.index, row.probability * column.probability, Vec2(column.remapped, row.remapped)};
}

}  // namespace pivol
