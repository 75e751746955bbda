// The film's sums are exact (film.h): the same samples added in one run or in parts merged in
// any grouping give the same mean and variance, bit for bit, even when their magnitudes span
// many orders (where plain double sums depend on the order).
#include "core/image/film.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "core/base/rng.h"

using namespace pivol;

TEST(Film, MergedPartsEqualOneRunBitForBit) {
    SampleStream s(42);
    std::vector<RGB> samples;
    for (int i = 0; i < 20000; ++i) {
        const double scale = std::pow(10.0, 12.0 * s.next() - 6.0);  // 1e-6 .. 1e6
        samples.push_back(RGB(s.next(), s.next(), s.next()) * scale);
    }
    Film one(1, 1);
    for (const RGB& v : samples) one.add_sample(0, 0, v);
    for (int trial = 0; trial < 20; ++trial) {
        // Random cut points, parts merged in a random order.
        std::vector<size_t> cuts = {0, samples.size()};
        for (int k = 0; k < 1 + trial; ++k) cuts.push_back(size_t(s.next() * samples.size()));
        std::sort(cuts.begin(), cuts.end());
        std::vector<Film> parts;
        for (size_t k = 0; k + 1 < cuts.size(); ++k) {
            parts.emplace_back(1, 1);
            for (size_t i = cuts[k]; i < cuts[k + 1]; ++i) parts.back().add_sample(0, 0, samples[i]);
        }
        std::shuffle(parts.begin(), parts.end(), std::mt19937(trial));
        Film merged(1, 1);
        for (const Film& p : parts) merged.merge(p);
        ASSERT_EQ(merged.count(0, 0), one.count(0, 0));
        for (int c = 0; c < 3; ++c) {
            EXPECT_EQ(merged.mean(0, 0)[c], one.mean(0, 0)[c]) << "trial " << trial;
            EXPECT_EQ(float(merged.variance_of_mean(0, 0)[c]), float(one.variance_of_mean(0, 0)[c]));
        }
    }
    // The plain double sum of the same samples does depend on the grouping: the test can fail.
    double forward = 0.0, backward = 0.0;
    for (const RGB& v : samples) forward += v.r;
    for (auto it = samples.rbegin(); it != samples.rend(); ++it) backward += it->r;
    EXPECT_NE(forward, backward);
}
