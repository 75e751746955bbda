// Pearson chi-square goodness-of-fit test of a direction sampler against its pdf, after
// Mitsuba 3's chi2.py: a (theta, phi) histogram around the lobe axis, expected counts from the
// pdf integrated per cell, cells with an expected count below 5 pooled, and the p-value of
// the statistic. Theta bins are denser towards the axis (theta = pi (i/N)^2) so narrow lobes
// are resolved.
#pragma once
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "core/base/math.h"

namespace pivol::test {

// Regularised upper incomplete gamma Q(a, x) (series below a+1, Lentz continued fraction above).
inline double gamma_q(double a, double x) {
    if (x <= 0.0) return 1.0;
    const double gln = std::lgamma(a);
    if (x < a + 1.0) {
        double ap = a, sum = 1.0 / a, del = sum;
        for (int n = 0; n < 10000; ++n) {
            ap += 1.0;
            del *= x / ap;
            sum += del;
            if (std::abs(del) < std::abs(sum) * 1e-15) break;
        }
        return 1.0 - sum * std::exp(-x + a * std::log(x) - gln);
    }
    double b = x + 1.0 - a, c = 1.0 / 1e-300, d = 1.0 / b, h = d;
    for (int i = 1; i < 10000; ++i) {
        const double an = -i * (i - a);
        b += 2.0;
        d = an * d + b;
        if (std::abs(d) < 1e-300) d = 1e-300;
        c = b + an / c;
        if (std::abs(c) < 1e-300) c = 1e-300;
        d = 1.0 / d;
        const double del = d * c;
        h *= del;
        if (std::abs(del - 1.0) < 1e-15) break;
    }
    return std::exp(-x + a * std::log(x) - gln) * h;
}

struct Chi2Result {
    double p_value;
    int dof;
    std::string table;  // observed/expected per pooled cell, for failure messages
};

// `sample` returns a unit direction; `pdf` its solid-angle density. Axis: the lobe's axis.
inline Chi2Result chi2_direction_test(const std::function<Vec3(int)>& sample,
                                      const std::function<double(const Vec3&)>& pdf, const Vec3& axis, int n_samples,
                                      int theta_bins = 40, int phi_bins = 8, int phi_steps = 4) {
    const Frame frame = Frame::from_normal(axis);
    auto theta_edge = [&](int i) {
        const double f = double(i) / theta_bins;
        return k_pi * f * f;
    };
    std::vector<double> observed(theta_bins * phi_bins, 0.0), expected(theta_bins * phi_bins, 0.0);
    for (int i = 0; i < n_samples; ++i) {
        const Vec3 local = frame.to_local(sample(i));
        const double theta = std::acos(std::clamp(local.z, -1.0, 1.0));
        double phi = std::atan2(local.y, local.x);
        if (phi < 0) phi += 2 * k_pi;
        const int ti = std::min(theta_bins - 1, int(std::sqrt(theta / k_pi) * theta_bins));
        const int pi = std::min(phi_bins - 1, int(phi / (2 * k_pi) * phi_bins));
        observed[ti * phi_bins + pi] += 1;
    }
    const int sub = 16;
    for (int t = 0; t < theta_bins; ++t)
        for (int p = 0; p < phi_bins; ++p) {
            // Simpson in theta and phi over the cell of pdf * sin(theta).
            const double t0 = theta_edge(t), t1 = theta_edge(t + 1);
            const double p0 = 2 * k_pi * p / phi_bins, p1 = 2 * k_pi * (p + 1) / phi_bins;
            double sum = 0.0;
            for (int a = 0; a <= 2 * sub; ++a)
                for (int b = 0; b <= phi_steps; ++b) {
                    const double th = t0 + (t1 - t0) * a / (2 * sub), ph = p0 + (p1 - p0) * b / phi_steps;
                    const double wa = (a == 0 || a == 2 * sub) ? 1 : (a % 2 ? 4 : 2);
                    const double wb = (b == 0 || b == phi_steps) ? 1 : (b % 2 ? 4 : 2);
                    const Vec3 d =
                        frame.to_world({std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)});
                    sum += wa * wb * pdf(d) * std::sin(th);
                }
            expected[t * phi_bins + p] = sum * (t1 - t0) / (6 * sub) * (p1 - p0) / (3 * phi_steps) * n_samples;
        }
    // Pool cells (in order) until each pooled cell expects at least 5 samples.
    double chi2 = 0.0, acc_o = 0.0, acc_e = 0.0;
    int cells = 0;
    Chi2Result r{};
    for (size_t i = 0; i < observed.size(); ++i) {
        acc_o += observed[i];
        acc_e += expected[i];
        if (acc_e >= 5.0 || i + 1 == observed.size()) {
            if (acc_e > 0)
                chi2 += (acc_o - acc_e) * (acc_o - acc_e) / acc_e;
            else if (acc_o > 0)
                chi2 = 1e300;  // samples where the pdf is zero
            r.table += std::to_string(int(acc_o)) + "/" + std::to_string(acc_e) + " ";
            ++cells;
            acc_o = acc_e = 0;
        }
    }
    r.dof = std::max(1, cells - 1);
    r.p_value = gamma_q(0.5 * r.dof, 0.5 * chi2);
    return r;
}

}  // namespace pivol::test
