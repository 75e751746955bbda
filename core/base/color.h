// RGB radiometric triplet (linear, no colour management), accumulated in double.
#pragma once
#include <algorithm>
#include <cmath>

namespace pivol {

struct RGB {
    double r = 0, g = 0, b = 0;
    constexpr RGB() = default;
    constexpr explicit RGB(double v) : r(v), g(v), b(v) {}
    constexpr RGB(double r_, double g_, double b_) : r(r_), g(g_), b(b_) {}

    double& operator[](int i) { return i == 0 ? r : (i == 1 ? g : b); }
    double operator[](int i) const { return i == 0 ? r : (i == 1 ? g : b); }

    RGB& operator+=(const RGB& o) {
        r += o.r;
        g += o.g;
        b += o.b;
        return *this;
    }
    RGB& operator*=(const RGB& o) {
        r *= o.r;
        g *= o.g;
        b *= o.b;
        return *this;
    }
    RGB& operator*=(double s) {
        r *= s;
        g *= s;
        b *= s;
        return *this;
    }
    friend RGB operator+(RGB a, const RGB& o) { return a += o; }
    friend RGB operator-(const RGB& a, const RGB& o) { return {a.r - o.r, a.g - o.g, a.b - o.b}; }
    friend RGB operator*(RGB a, const RGB& o) { return a *= o; }
    friend RGB operator*(RGB a, double s) { return a *= s; }
    friend RGB operator*(double s, RGB a) { return a *= s; }
    friend RGB operator/(const RGB& a, double s) { return {a.r / s, a.g / s, a.b / s}; }
    friend RGB operator/(const RGB& a, const RGB& o) { return {a.r / o.r, a.g / o.g, a.b / o.b}; }
    friend bool operator==(const RGB& a, const RGB& o) = default;

    double max() const { return std::max({r, g, b}); }
    double min() const { return std::min({r, g, b}); }
    double luminance() const { return 0.2126 * r + 0.7152 * g + 0.0722 * b; }  // Rec. 709 primaries
    double mean() const { return (r + g + b) / 3.0; }
    bool is_black() const { return r == 0 && g == 0 && b == 0; }
    bool is_finite() const { return std::isfinite(r) && std::isfinite(g) && std::isfinite(b); }
};

// The larger of a and b per channel.
inline RGB max(const RGB& a, const RGB& b) { return {std::max(a.r, b.r), std::max(a.g, b.g), std::max(a.b, b.b)}; }
// Transmittance exp(-tau) per channel.
inline RGB exp_neg(const RGB& tau) { return {std::exp(-tau.r), std::exp(-tau.g), std::exp(-tau.b)}; }

}  // namespace pivol
