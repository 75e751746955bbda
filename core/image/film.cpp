// Film accumulation.
#include "core/image/film.h"

#include <algorithm>
#include <cstdint>

namespace pivol {

Film::Film(int width, int height) : m_width(width), m_height(height), m_pixels(size_t(width) * height) {}

namespace {
// sum += v, with the addition's exact rounding error added to err (Knuth's TwoSum).
void add_exactly(RGB& sum, RGB& err, const RGB& v) {
    for (int c = 0; c < 3; ++c) {
        const double s = sum[c] + v[c], b = s - sum[c];
        err[c] += (sum[c] - (s - b)) + (v[c] - b);
        sum[c] = s;
    }
}
RGB total(const RGB& sum, const RGB& err) { return sum + err; }
}  // namespace

void Film::add_sample(int x, int y, const RGB& v) {
    Pixel& p = m_pixels[index(x, y)];
    add_exactly(p.sum, p.sum_err, v);
    add_exactly(p.sum_sq, p.sum_sq_err, v * v);
    ++p.count;
    ++p.taken;
}

void Film::start_at_sample(uint32_t first) {
    for (Pixel& p : m_pixels) p.taken = first;
}

void Film::merge(const Film& other) {
    for (size_t i = 0; i < m_pixels.size(); ++i) merge_into(m_pixels[i], other.m_pixels[i]);
}

void Film::merge_into(Pixel& p, const Pixel& q) {
    add_exactly(p.sum, p.sum_err, q.sum);
    p.sum_err += q.sum_err;
    add_exactly(p.sum_sq, p.sum_sq_err, q.sum_sq);
    p.sum_sq_err += q.sum_sq_err;
    p.count += q.count;
    p.taken = std::max(p.taken, q.taken);
}

uint32_t Film::min_taken() const {
    uint32_t m = UINT32_MAX;
    for (const Pixel& p : m_pixels) m = std::min(m, p.taken);
    return m_pixels.empty() ? 0 : m;
}

uint32_t Film::max_taken() const {
    uint32_t m = 0;
    for (const Pixel& p : m_pixels) m = std::max(m, p.taken);
    return m;
}

RGB Film::mean(int x, int y) const {
    const Pixel& p = m_pixels[index(x, y)];
    return p.count ? total(p.sum, p.sum_err) / double(p.count) : RGB(0.0);
}

RGB Film::variance_of_mean(int x, int y) const {
    const Pixel& p = m_pixels[index(x, y)];
    if (p.count < 2) return RGB(0.0);
    const double n = double(p.count);
    const RGB m = total(p.sum, p.sum_err) / n;
    RGB var = (total(p.sum_sq, p.sum_sq_err) / n - m * m) * (n / (n - 1.0)) / n;
    for (int c = 0; c < 3; ++c) var[c] = std::max(0.0, var[c]);
    return var;
}

std::vector<float> Film::interleave(RGB (Film::*per_pixel)(int, int) const) const {
    std::vector<float> out(m_pixels.size() * 3);
    for (int y = 0; y < m_height; ++y)
        for (int x = 0; x < m_width; ++x) {
            const RGB v = (this->*per_pixel)(x, y);
            for (int c = 0; c < 3; ++c) out[index(x, y) * 3 + c] = float(v[c]);
        }
    return out;
}

std::vector<float> Film::mean_rgb() const { return interleave(&Film::mean); }
std::vector<float> Film::variance_rgb() const { return interleave(&Film::variance_of_mean); }

}  // namespace pivol
