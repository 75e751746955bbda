// Film accumulation.
#include "core/image/film.h"

#include <algorithm>
#include <cstdint>

#include "core/base/exact_sum.h"

namespace pivol {

Film::Film(int width, int height, bool with_features)
    : m_width(width),
      m_height(height),
      m_pixels(size_t(width) * height),
      m_features(with_features ? size_t(width) * height : 0) {}

namespace {
void add_exactly(RGB& sum, RGB& err, const RGB& v) {
    for (int c = 0; c < 3; ++c) pivol::add_exactly(sum[c], err[c], v[c]);
}
RGB total(const RGB& sum, const RGB& err) { return sum + err; }
}  // namespace

void FeatureSums::add(uint32_t sample_index, const RGB& colour, const PixelFeatures& f) {
    const bool even = sample_index % 2 == 0;
    const double values[k_values] = {f.albedo.r,
                                     f.albedo.g,
                                     f.albedo.b,
                                     f.normal.x,
                                     f.normal.y,
                                     f.normal.z,
                                     f.depth,
                                     even ? colour.r : 0.0,
                                     even ? colour.g : 0.0,
                                     even ? colour.b : 0.0};
    for (int i = 0; i < k_values; ++i) pivol::add_exactly(sum[i], err[i], values[i]);
    even_count += even;
}

void FeatureSums::merge(const FeatureSums& other) {
    for (int i = 0; i < k_values; ++i) {
        pivol::add_exactly(sum[i], err[i], other.sum[i]);
        err[i] += other.err[i];
    }
    even_count += other.even_count;
}

void Film::add_sample(int x, int y, const RGB& v) {
    Pixel& p = m_pixels[index(x, y)];
    add_exactly(p.sum, p.sum_err, v);
    add_exactly(p.sum_sq, p.sum_sq_err, v * v);
    ++p.count;
    ++p.taken;
}

void Film::add_sample(int x, int y, const RGB& v, const PixelFeatures& features) {
    m_features[index(x, y)].add(pixel(x, y).taken, v, features);
    add_sample(x, y, v);
}

void Film::merge_pixel(int x, int y, const Pixel& samples, const FeatureSums* features) {
    merge_into(m_pixels[index(x, y)], samples);
    if (features) m_features[index(x, y)].merge(*features);
}

void Film::reset_pixel(int x, int y, uint32_t next) {
    m_pixels[index(x, y)] = Pixel{};
    m_pixels[index(x, y)].taken = next;
    if (has_features()) m_features[index(x, y)] = FeatureSums{};
}

void Film::start_at_sample(uint32_t first) {
    for (Pixel& p : m_pixels) p.taken = first;
}

void Film::merge(const Film& other) {
    for (size_t i = 0; i < m_pixels.size(); ++i) merge_into(m_pixels[i], other.m_pixels[i]);
    for (size_t i = 0; i < m_features.size(); ++i) m_features[i].merge(other.m_features[i]);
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

namespace {
// A half's mean and the variance of that mean, from the pixel's sample variance.
void put_half(std::vector<float>& mean, std::vector<float>& variance, size_t i, const RGB& sum, uint32_t n,
              const RGB& sample_variance) {
    for (int c = 0; c < 3; ++c) {
        mean[3 * i + c] = n ? float(sum[c] / n) : 0.0f;
        variance[3 * i + c] = n ? float(sample_variance[c] / n) : 0.0f;
    }
}
}  // namespace

FeatureImages Film::feature_images() const {
    const size_t n = m_pixels.size();
    FeatureImages out{std::vector<float>(3 * n), std::vector<float>(3 * n), std::vector<float>(n),
                      std::vector<float>(3 * n), std::vector<float>(3 * n), std::vector<float>(3 * n),
                      std::vector<float>(3 * n)};
    for (int y = 0; y < m_height; ++y)
        for (int x = 0; x < m_width; ++x) {
            const size_t i = index(x, y);
            const FeatureSums& f = m_features[i];
            const Pixel& p = m_pixels[i];
            const double count = std::max<uint32_t>(p.count, 1);
            for (int c = 0; c < 3; ++c) {
                out.albedo[3 * i + c] = float(f.total(FeatureSums::k_albedo + c) / count);
                out.normal[3 * i + c] = float(f.total(FeatureSums::k_normal + c) / count);
            }
            out.depth[i] = float(f.total(FeatureSums::k_depth) / count);
            const RGB even_sum(f.total(FeatureSums::k_even_colour), f.total(FeatureSums::k_even_colour + 1),
                               f.total(FeatureSums::k_even_colour + 2));
            const RGB sample_variance = variance_of_mean(x, y) * double(p.count);
            put_half(out.even, out.even_variance, i, even_sum, f.even_count, sample_variance);
            put_half(out.odd, out.odd_variance, i, total(p.sum, p.sum_err) - even_sum, p.count - f.even_count,
                     sample_variance);
        }
    return out;
}

}  // namespace pivol
