// Spectra to RGB: Wyman, Sloan and Shirley 2013's colour-matching functions, Planck's law,
// the sRGB matrix and the Bradford adaptation.
#include "core/scene/pbrt/pbrt_spectra.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace pivol {

namespace {

constexpr double k_lambda_min = 360.0, k_lambda_max = 830.0;

// Wyman et al. 2013, eq. 1: a Gaussian with one width below its mean and another above it.
double piecewise_gaussian(double lambda, double mean, double below, double above) {
    const double t = (lambda - mean) / (lambda < mean ? below : above);
    return std::exp(-0.5 * t * t);
}

// Wyman et al. 2013, eq. 2 (their constants are in Angstroms: here in nm).
Vec3 colour_matching(double lambda) {
    const double x = 1.056 * piecewise_gaussian(lambda, 599.8, 37.9, 31.0) +
                     0.362 * piecewise_gaussian(lambda, 442.0, 16.0, 26.7) -
                     0.065 * piecewise_gaussian(lambda, 501.1, 20.4, 26.2);
    const double y =
        0.821 * piecewise_gaussian(lambda, 568.8, 46.9, 40.5) + 0.286 * piecewise_gaussian(lambda, 530.9, 16.3, 31.1);
    const double z =
        1.217 * piecewise_gaussian(lambda, 437.0, 11.8, 36.0) + 0.681 * piecewise_gaussian(lambda, 459.0, 26.0, 13.8);
    return {x, y, z};
}

double value_at(const TabulatedSpectrum& s, double lambda) {
    if (s.empty() || lambda < s.front().first || lambda > s.back().first) return 0.0;
    const auto above = std::lower_bound(s.begin(), s.end(), lambda,
                                        [](const std::pair<double, double>& p, double l) { return p.first < l; });
    if (above == s.begin()) return above->second;
    const auto below = above - 1;
    const double t = (lambda - below->first) / (above->first - below->first);
    return below->second + t * (above->second - below->second);
}

// Sums over 1-nm steps, as pbrt-v4's InnerProduct.
Vec3 xyz_sum(const TabulatedSpectrum& s) {
    Vec3 sum(0.0);
    for (double lambda = k_lambda_min; lambda <= k_lambda_max; lambda += 1.0)
        sum += value_at(s, lambda) * colour_matching(lambda);
    return sum;
}

// Linear sRGB from XYZ (IEC 61966-2-1), as columns for glm.
const Mat3 k_srgb_from_xyz = glm::transpose(
    Mat3(3.2404542, -1.5371385, -0.4985314, -0.9692660, 1.8760108, 0.0415560, 0.0556434, -0.2040259, 1.0572252));

// Bradford's cone response (Lam 1985), rows as in the literature.
const Mat3 k_bradford = glm::transpose(Mat3(0.8951, 0.2664, -0.1614, -0.7502, 1.7135, 0.0367, 0.0389, -0.0685, 1.0296));

RGB to_rgb(const Vec3& xyz) {
    const Vec3 rgb = k_srgb_from_xyz * xyz;
    return RGB(rgb.x, rgb.y, rgb.z);
}

}  // namespace

Vec3 cie_xyz(const TabulatedSpectrum& spectrum) {
    static const double k_flat_y = xyz_sum({{k_lambda_min, 1.0}, {k_lambda_max, 1.0}}).y;
    return xyz_sum(spectrum) / k_flat_y;
}

RGB emission_rgb(const TabulatedSpectrum& spectrum) {
    const Vec3 xyz = cie_xyz(spectrum);
    if (!(xyz.y > 0.0)) return RGB(0.0);
    return to_rgb(xyz / xyz.y);
}

RGB coefficient_rgb(const TabulatedSpectrum& spectrum) {
    // The equal-energy white of these matching functions, and sRGB's D65 (x 0.3127, y 0.3290).
    static const Vec3 k_white_e = cie_xyz({{k_lambda_min, 1.0}, {k_lambda_max, 1.0}});
    static const Vec3 k_white_d65(0.3127 / 0.3290, 1.0, (1.0 - 0.3127 - 0.3290) / 0.3290);
    static const Mat3 k_adapt = [] {
        const Vec3 from = k_bradford * k_white_e, to = k_bradford * k_white_d65;
        Mat3 gain(1.0);
        for (int c = 0; c < 3; ++c) gain[c][c] = to[c] / from[c];
        return glm::inverse(k_bradford) * gain * k_bradford;
    }();
    return to_rgb(k_adapt * cie_xyz(spectrum));
}

TabulatedSpectrum blackbody_spectrum(double kelvin) {
    constexpr double c = 299792458.0, h = 6.62606957e-34, kb = 1.3806488e-23;
    auto planck = [&](double nm) {
        const double l = nm * 1e-9;
        return 2.0 * h * c * c / (std::pow(l, 5) * (std::exp(h * c / (l * kb * kelvin)) - 1.0));
    };
    const double peak = planck(2.8977721e-3 / kelvin * 1e9);  // Wien's displacement law
    TabulatedSpectrum s;
    for (double lambda = k_lambda_min; lambda <= k_lambda_max; lambda += 1.0)
        s.emplace_back(lambda, planck(lambda) / peak);
    return s;
}

namespace {
// Schott's catalogue values of n_d.
const std::map<std::string, double> k_glasses = {
    {"glass-BK7", 1.5168}, {"glass-BAF10", 1.6700}, {"glass-FK51A", 1.4866}, {"glass-LASF9", 1.8503}};
}  // namespace

std::optional<double> named_glass_ior(const std::string& name) {
    const auto it = k_glasses.find(name);
    if (it == k_glasses.end()) return std::nullopt;
    return it->second;
}

std::vector<std::string> named_glass_names() {
    std::vector<std::string> names;
    for (const auto& [name, ior] : k_glasses) names.push_back(name);
    return names;
}

}  // namespace pivol
