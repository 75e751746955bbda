// Counter-based random numbers: determinism, range, and independence of streams.
#include "core/base/rng.h"

#include <gtest/gtest.h>

using namespace pivol;

TEST(Rng, SameCounterSameNumbers) {
    SampleStream a(7, 123, 4), b(7, 123, 4);
    for (int i = 0; i < 100; ++i) EXPECT_EQ(a.next(), b.next());
}

TEST(Rng, UniformMeanAndRange) {
    SampleStream s(1, 2, 3);
    double sum = 0.0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
        const double u = s.next();
        ASSERT_GE(u, 0.0);
        ASSERT_LT(u, 1.0);
        sum += u;
    }
    // mean of U(0,1): 0.5 with standard error 1/sqrt(12 n)
    EXPECT_NEAR(sum / n, 0.5, 5.0 / std::sqrt(12.0 * n));
}

TEST(Rng, NeighbouringPixelsDecorrelated) {
    double sxy = 0.0;
    const int n = 100000;
    for (int p = 0; p < n; ++p) {
        SampleStream a(0, uint64_t(p), 0), b(0, uint64_t(p + 1), 0);
        sxy += (a.next() - 0.5) * (b.next() - 0.5);
    }
    // correlation estimate ~ N(0, 1/n) after scaling by 12
    EXPECT_NEAR(12.0 * sxy / n, 0.0, 5.0 / std::sqrt(double(n)));
}

TEST(Rng, PixelOffsetsAreLowDiscrepancy) {
    // 256 R2 points: each of 16 strips in x and in y holds 16 +- 2 points (a Kronecker
    // sequence's 1-D projections have bounded discrepancy); random points would deviate by ~4.
    for (uint64_t pixel : {0ull, 99ull, 123456ull}) {
        int rows[16] = {0}, cols[16] = {0};
        for (int s = 0; s < 256; ++s) {
            const Vec2 u = pixel_sample_offset(3, pixel, uint64_t(s));
            ASSERT_GE(u.x, 0.0);
            ASSERT_LT(u.x, 1.0);
            ASSERT_GE(u.y, 0.0);
            ASSERT_LT(u.y, 1.0);
            ++cols[int(u.x * 16)];
            ++rows[int(u.y * 16)];
        }
        for (int i = 0; i < 16; ++i) {
            EXPECT_NEAR(cols[i], 16, 2);
            EXPECT_NEAR(rows[i], 16, 2);
        }
    }
}
