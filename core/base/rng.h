// Counter-based random numbers: every value is a hash of (seed, pixel, sample, dimension),
// so an image is bit-identical whatever the thread count or the order tiles are rendered in,
// and any single sample can be replayed.
#pragma once
#include <cstdint>

#include "core/base/math.h"

namespace pivol {

// splitmix64 finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mixer of full avalanche.
// docs/physics.md section 2 notes that a badly seeded generator biases slab results at 1e-4.
constexpr uint64_t mix64(uint64_t z) {
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

inline double to_unit_double(uint64_t bits) { return double(bits >> 11) * 0x1.0p-53; }

// The random numbers of one camera sample: dimension d gives hash(key, d), uniform in [0, 1).
class SampleStream {
public:
    SampleStream(uint64_t seed, uint64_t pixel_index, uint64_t sample_index)
        : m_key(mix64(mix64(mix64(seed) ^ pixel_index) ^ sample_index)) {}
    explicit SampleStream(uint64_t key) : m_key(mix64(key)) {}

    double next() { return to_unit_double(mix64(m_key ^ mix64(m_dimension++))); }
    Vec2 next2() {
        const double u = next();
        return {u, next()};
    }

private:
    uint64_t m_key;
    uint64_t m_dimension = 0;
};

// Pixel sample positions: the R2 low-discrepancy sequence (Roberts 2018, generalised golden
// ratio) with a per-pixel Cranley-Patterson rotation, so that any prefix of samples is well
// stratified over the pixel and neighbouring pixels are decorrelated.
inline Vec2 pixel_sample_offset(uint64_t seed, uint64_t pixel_index, uint64_t sample_index) {
    constexpr double a1 = 0.7548776662466927;  // 1/phi2, phi2 the plastic number
    constexpr double a2 = 0.5698402909980532;  // 1/phi2^2
    SampleStream rotation(mix64(seed) ^ mix64(pixel_index + 0x51ed27ull));
    const Vec2 rot = rotation.next2();
    const double i = double(sample_index);
    Vec2 u(rot.x + a1 * i, rot.y + a2 * i);
    return u - glm::floor(u);
}

}  // namespace pivol
