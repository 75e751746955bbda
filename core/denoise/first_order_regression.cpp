// The regression's windows: normal equations accumulated per pixel, solved by Cholesky.
#include "core/denoise/first_order_regression.h"

#include <algorithm>
#include <cmath>

#include "core/base/parallel.h"

namespace pivol {

void solve_normal_equations(std::vector<double>& A, std::vector<double>& b, int d, std::vector<double>& beta,
                            double drop) {
    std::vector<double> scale(d);
    for (int i = 0; i < d; ++i) scale[i] = A[i * d + i] > 0.0 ? 1.0 / std::sqrt(A[i * d + i]) : 0.0;
    for (int i = 0; i < d; ++i) {
        for (int j = 0; j < d; ++j) A[i * d + j] *= scale[i] * scale[j];
        for (int c = 0; c < 3; ++c) b[i * 3 + c] *= scale[i];
    }
    // A = L L^T in place (lower triangle); a dropped variable's row and column are zero.
    std::vector<bool> kept(d, false);
    for (int j = 0; j < d; ++j) {
        double pivot = A[j * d + j];
        for (int m = 0; m < j; ++m) pivot -= A[j * d + m] * A[j * d + m];
        if (!(pivot > drop)) {
            for (int i = j; i < d; ++i) A[i * d + j] = 0.0;
            continue;
        }
        kept[j] = true;
        const double l = std::sqrt(pivot);
        A[j * d + j] = l;
        for (int i = j + 1; i < d; ++i) {
            double v = A[i * d + j];
            for (int m = 0; m < j; ++m) v -= A[i * d + m] * A[j * d + m];
            A[i * d + j] = v / l;
        }
    }
    beta.assign(size_t(d) * 3, 0.0);
    for (int c = 0; c < 3; ++c) {
        std::vector<double> z(d, 0.0);
        for (int i = 0; i < d; ++i) {
            if (!kept[i]) continue;
            double v = b[i * 3 + c];
            for (int m = 0; m < i; ++m) v -= A[i * d + m] * z[m];
            z[i] = v / A[i * d + i];
        }
        for (int i = d - 1; i >= 0; --i) {
            if (!kept[i]) continue;
            double v = z[i];
            for (int m = i + 1; m < d; ++m) v -= A[m * d + i] * beta[m * 3 + c];
            beta[i * 3 + c] = v / A[i * d + i];
        }
        for (int i = 0; i < d; ++i) beta[i * 3 + c] *= scale[i];
    }
}

namespace {

// One tile's contribution: the weighted predictions over the tile grown by the window.
struct TileAccumulation {
    PixelRect area;
    std::vector<double> colour;  // RGB
    std::vector<double> weight;
};

// The regressors of pixel q in the window of p: 1, the offset, the features' differences.
void regressors(const Planes& features, int x, int y, int qx, int qy, double* row) {
    row[0] = 1.0;
    row[1] = qx - x;
    row[2] = qy - y;
    const float *fp = features.at(x, y), *fq = features.at(qx, qy);
    for (int c = 0; c < features.channels; ++c) row[3 + c] = double(fq[c]) - fp[c];
}

TileAccumulation regress_tile(const Planes& image, const Planes& guide, const Planes& guide_variance,
                              const Planes& features, const NlMeansWindow& window, const PixelRect& tile) {
    const int R = window.search_radius, side = 2 * R + 1, d = 3 + features.channels;
    const PixelRect area = tile.grown(R).clipped(image.width, image.height);
    TileAccumulation acc{area, std::vector<double>(size_t(area.width()) * area.height() * 3, 0.0),
                         std::vector<double>(size_t(area.width()) * area.height(), 0.0)};
    std::vector<std::vector<float>> weights(size_t(side) * side);
    for (int dy = -R; dy <= R; ++dy)
        for (int dx = -R; dx <= R; ++dx)
            nl_means_weights(guide, guide_variance, tile, dx, dy, window.patch_radius, window.k,
                             weights[size_t(dy + R) * side + (dx + R)]);
    std::vector<double> A(size_t(d) * d), b(size_t(d) * 3), beta, row(d);
    for (int y = tile.y0; y < tile.y1; ++y)
        for (int x = tile.x0; x < tile.x1; ++x) {
            const size_t in_tile = size_t(y - tile.y0) * tile.width() + (x - tile.x0);
            const PixelRect win = PixelRect{x, y, x + 1, y + 1}.grown(R).clipped(image.width, image.height);
            std::fill(A.begin(), A.end(), 0.0);
            std::fill(b.begin(), b.end(), 0.0);
            for (int qy = win.y0; qy < win.y1; ++qy)
                for (int qx = win.x0; qx < win.x1; ++qx) {
                    const float w = weights[size_t(qy - y + R) * side + (qx - x + R)][in_tile];
                    if (w == 0.0f) continue;
                    regressors(features, x, y, qx, qy, row.data());
                    const float* colour = image.at(qx, qy);
                    for (int i = 0; i < d; ++i) {
                        const double wi = w * row[i];
                        for (int j = 0; j <= i; ++j) A[i * d + j] += wi * row[j];
                        for (int c = 0; c < 3; ++c) b[i * 3 + c] += wi * colour[c];
                    }
                }
            for (int i = 0; i < d; ++i)
                for (int j = 0; j < i; ++j) A[j * d + i] = A[i * d + j];
            solve_normal_equations(A, b, d, beta);
            for (int qy = win.y0; qy < win.y1; ++qy)
                for (int qx = win.x0; qx < win.x1; ++qx) {
                    const float w = weights[size_t(qy - y + R) * side + (qx - x + R)][in_tile];
                    if (w == 0.0f) continue;
                    regressors(features, x, y, qx, qy, row.data());
                    const size_t out = size_t(qy - area.y0) * area.width() + (qx - area.x0);
                    for (int c = 0; c < 3; ++c) {
                        double predicted = 0.0;
                        for (int i = 0; i < d; ++i) predicted += row[i] * beta[i * 3 + c];
                        acc.colour[out * 3 + c] += w * predicted;
                    }
                    acc.weight[out] += w;
                }
        }
    return acc;
}

}  // namespace

Planes collaborative_regression(const Planes& image, const Planes& guide, const Planes& guide_variance,
                                const Planes& features, const NlMeansWindow& window) {
    const std::vector<PixelRect> tiles = denoiser_tiles(image.width, image.height, 32);
    std::vector<TileAccumulation> parts(tiles.size());
    parallel_for_index(0, int(tiles.size()), [&](int t) {
        parts[t] = regress_tile(image, guide, guide_variance, features, window, tiles[t]);
    });
    std::vector<double> colour(size_t(image.width) * image.height * 3, 0.0),
        weight(size_t(image.width) * image.height, 0.0);
    for (const TileAccumulation& part : parts)
        for (int y = part.area.y0; y < part.area.y1; ++y)
            for (int x = part.area.x0; x < part.area.x1; ++x) {
                const size_t from = size_t(y - part.area.y0) * part.area.width() + (x - part.area.x0);
                const size_t to = size_t(y) * image.width + x;
                for (int c = 0; c < 3; ++c) colour[to * 3 + c] += part.colour[from * 3 + c];
                weight[to] += part.weight[from];
            }
    Planes result(image.width, image.height, 3);
    for (size_t i = 0; i < weight.size(); ++i)
        for (int c = 0; c < 3; ++c) result.values[i * 3 + c] = float(colour[i * 3 + c] / weight[i]);
    return result;
}

}  // namespace pivol
