// The regression's windows: normal equations accumulated per pixel, solved by Cholesky.
#include "core/denoise/first_order_regression.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/base/parallel.h"
#include "core/base/vector_clones.h"
#include "core/denoise/flat_neighbourhoods.h"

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

// One window's neighbours with a weight, column by column (so that the sums over them are
// contiguous): their regressors (1, the offset, the features' differences from the centre's),
// the same times their weights, their colours, and where their predictions go.
struct WindowColumns {
    int all = 0;  // regressors: 1, the offset's two and the features
    int d = 0;    // of which the window's system keeps the first d
    size_t n = 0;
    std::vector<double> x, weighted_x;  // `all` columns of n
    std::vector<double> colour;         // 3 columns of n
    std::vector<double> prediction;     // 3 columns of n: the fit at each neighbour
    std::vector<double> weight;
    std::vector<size_t> pixel;   // index into the image
    std::vector<size_t> target;  // index into the tile's accumulation
    void reserve(int regressors, size_t capacity) {
        all = regressors;
        x.resize(size_t(all) * capacity);
        weighted_x.resize(size_t(all) * capacity);
        colour.resize(3 * capacity);
        prediction.resize(3 * capacity);
        weight.resize(capacity);
        pixel.resize(capacity);
        target.resize(capacity);
    }
    size_t capacity() const { return weight.size(); }
    double* column(std::vector<double>& v, int i) { return v.data() + size_t(i) * capacity(); }
    const double* column(const std::vector<double>& v, int i) const { return v.data() + size_t(i) * capacity(); }
};

// `weights`: per pixel of the tile, its (2R+1)^2 neighbours' weights in row order.
PIVOL_VECTOR_CLONES void gather_window(const Planes& image, const Planes& features, const float* weights, int x, int y,
                                       int R, const PixelRect& area, WindowColumns& w) {
    const PixelRect win = PixelRect{x, y, x + 1, y + 1}.grown(R).clipped(image.width, image.height);
    const int side = 2 * R + 1;
    size_t n = 0;
    for (int qy = win.y0; qy < win.y1; ++qy)
        for (int qx = win.x0; qx < win.x1; ++qx) {
            const float weight = weights[size_t(qy - y + R) * side + (qx - x + R)];
            if (weight == 0.0f) continue;
            w.weight[n] = weight;
            w.pixel[n] = size_t(qy) * image.width + qx;
            w.column(w.x, 0)[n] = 1.0;
            w.column(w.x, 1)[n] = qx - x;
            w.column(w.x, 2)[n] = qy - y;
            w.target[n] = size_t(qy - area.y0) * area.width() + (qx - area.x0);
            ++n;
        }
    w.n = n;
    // A feature equal to the centre's at every neighbour (an albedo constant over a medium, every
    // feature on a background) is a column of zeros, which the solve would drop: leaving it out
    // of the system gives the same fit at a fraction of the sums.
    const int C = features.channels;
    const float* fp = features.at(x, y);
    w.d = 3;
    for (int c = 0; c < C; ++c) {
        double* column = w.column(w.x, w.d);
        bool varies = false;
        for (size_t k = 0; k < n; ++k) {
            column[k] = double(features.values[w.pixel[k] * C + c]) - fp[c];
            varies |= column[k] != 0.0;
        }
        w.d += varies;
    }
    for (int c = 0; c < 3; ++c) {
        double* column = w.column(w.colour, c);
        for (size_t k = 0; k < n; ++k) column[k] = image.values[w.pixel[k] * 3 + c];
    }
    for (int i = 0; i < w.d; ++i) {
        const double* xi = w.column(w.x, i);
        double* wxi = w.column(w.weighted_x, i);
        for (size_t k = 0; k < n; ++k) wxi[k] = w.weight[k] * xi[k];
    }
}

// Four partial sums: independent chains of additions, which the processor overlaps (one chain
// waits out every addition's latency; reordering the additions is the compiler's to refuse).
[[gnu::always_inline]] inline double dot(const double* a, const double* b, size_t n) {
    double s[4] = {0.0, 0.0, 0.0, 0.0};
    size_t k = 0;
    for (; k + 4 <= n; k += 4)
        for (int l = 0; l < 4; ++l) s[l] += a[k + l] * b[k + l];
    for (; k < n; ++k) s[0] += a[k] * b[k];
    return (s[0] + s[1]) + (s[2] + s[3]);
}

// The normal equations of the window's weighted least squares: A = X^T W X, b = X^T W Y.
PIVOL_VECTOR_CLONES void normal_equations(const WindowColumns& w, std::vector<double>& A, std::vector<double>& b) {
    const int d = w.d;
    for (int i = 0; i < d; ++i) {
        const double* wxi = w.column(w.weighted_x, i);
        for (int j = 0; j <= i; ++j) A[size_t(i) * d + j] = A[size_t(j) * d + i] = dot(wxi, w.column(w.x, j), w.n);
        for (int c = 0; c < 3; ++c) b[i * 3 + c] = dot(wxi, w.column(w.colour, c), w.n);
    }
}

// Adds the fit's weighted prediction at every neighbour to the tile's accumulation: the
// predictions column by column (contiguous, so the loop runs over several neighbours at once),
// each a sum over the regressors in their order, then their weighted sums into the tile.
PIVOL_VECTOR_CLONES void accumulate_predictions(WindowColumns& w, const std::vector<double>& beta,
                                                TileAccumulation& acc) {
    for (int c = 0; c < 3; ++c) {
        double* predicted = w.column(w.prediction, c);
        std::fill(predicted, predicted + w.n, 0.0);
        for (int i = 0; i < w.d; ++i) {
            const double* x = w.column(w.x, i);
            const double b = beta[i * 3 + c];
            for (size_t k = 0; k < w.n; ++k) predicted[k] += x[k] * b;
        }
    }
    for (size_t k = 0; k < w.n; ++k) {
        const size_t out = w.target[k];
        for (int c = 0; c < 3; ++c) acc.colour[out * 3 + c] += w.weight[k] * w.column(w.prediction, c)[k];
        acc.weight[out] += w.weight[k];
    }
}

// A window whose weights are all 1 and whose colour is one value (FlatNeighbourhoods): its fit is
// that colour, which it adds with weight 1 at each of its pixels.
void accumulate_flat_window(const Planes& image, int x, int y, int R, TileAccumulation& acc) {
    const PixelRect win = PixelRect{x, y, x + 1, y + 1}.grown(R).clipped(image.width, image.height);
    const float* colour = image.at(x, y);
    for (int qy = win.y0; qy < win.y1; ++qy)
        for (int qx = win.x0; qx < win.x1; ++qx) {
            const size_t out = size_t(qy - acc.area.y0) * acc.area.width() + (qx - acc.area.x0);
            for (int c = 0; c < 3; ++c) acc.colour[out * 3 + c] += colour[c];
            acc.weight[out] += 1.0;
        }
}

// A pass's windows in one tile: their centres, and each fitted one's weights of its (2R+1)^2
// neighbours in row order (contiguous).
struct PassWindows {
    struct Centre {
        int x, y;
        bool flat;
        size_t fitted;  // a fitted centre's index among them
    };
    std::vector<Centre> centres;
    std::vector<float> weights;
};

// Each pass's windows over the tile: their centres, the flat ones marked, with room for the
// fitted ones' weights; `fitted_area` the fitted centres' bounds, `every` the gcd of the strides
// (the distances are needed at its multiples).
std::vector<PassWindows> plan_windows(const FlatNeighbourhoods& flat, const std::vector<RegressionPass>& passes,
                                      const PixelRect& tile, size_t neighbours, PixelRect& fitted_area, int& every) {
    fitted_area = PixelRect::nothing();
    every = 0;
    std::vector<PassWindows> windows(passes.size());
    for (size_t i = 0; i < passes.size(); ++i) {
        const int stride = passes[i].centre_stride;
        every = std::gcd(every, stride);
        size_t fitted = 0;
        for (int y = tile.first_y(stride); y < tile.y1; y += stride)
            for (int x = tile.first_x(stride); x < tile.x1; x += stride) {
                const bool is_flat = flat.flat(x, y);
                windows[i].centres.push_back({x, y, is_flat, fitted});
                if (is_flat) continue;
                ++fitted;
                fitted_area = fitted_area.including(x, y);
            }
        windows[i].weights.resize(fitted * neighbours);
    }
    return windows;
}

// The fitted windows' NL-means weights, every pass's from one set of distances per offset.
void weigh_windows(const Planes& guide, const Planes& guide_variance, int patch_radius, int R,
                   const std::vector<RegressionPass>& passes, const PixelRect& fitted_area, int every,
                   std::vector<PassWindows>& windows) {
    const int side = 2 * R + 1;
    const size_t neighbours = size_t(side) * side;
    std::vector<float> distances;
    NlMeansScratch scratch;
    for (int dy = -R; dy <= R && !fitted_area.empty(); ++dy)
        for (int dx = -R; dx <= R; ++dx) {
            nl_means_distances(guide, guide_variance, fitted_area, every, dx, dy, patch_radius, distances, scratch);
            const size_t offset = size_t(dy + R) * side + (dx + R);
            for (size_t i = 0; i < passes.size(); ++i)
                for (const PassWindows::Centre& c : windows[i].centres)
                    if (!c.flat)
                        windows[i].weights[c.fitted * neighbours + offset] = nl_means_weight(
                            distances[size_t(c.y - fitted_area.y0) * fitted_area.width() + (c.x - fitted_area.x0)],
                            passes[i].k);
        }
}

// Each pass's accumulation over the tile.
std::vector<TileAccumulation> regress_tile(const Planes& image, const Planes& guide, const Planes& guide_variance,
                                           const Planes& features, const FlatNeighbourhoods& flat, int patch_radius,
                                           int R, const std::vector<RegressionPass>& passes, const PixelRect& tile) {
    const int side = 2 * R + 1, d = 3 + features.channels;
    const size_t neighbours = size_t(side) * side;
    const PixelRect area = tile.grown(R).clipped(image.width, image.height);
    PixelRect fitted_area;
    int every;
    std::vector<PassWindows> windows = plan_windows(flat, passes, tile, neighbours, fitted_area, every);
    weigh_windows(guide, guide_variance, patch_radius, R, passes, fitted_area, every, windows);
    std::vector<double> A(size_t(d) * d), b(size_t(d) * 3), beta;
    WindowColumns columns;
    columns.reserve(d, neighbours);
    std::vector<TileAccumulation> out;
    for (const PassWindows& pass : windows) {
        TileAccumulation acc{area, std::vector<double>(size_t(area.width()) * area.height() * 3, 0.0),
                             std::vector<double>(size_t(area.width()) * area.height(), 0.0)};
        for (const PassWindows::Centre& c : pass.centres) {
            if (c.flat) {
                accumulate_flat_window(image, c.x, c.y, R, acc);
                continue;
            }
            gather_window(image, features, &pass.weights[c.fitted * neighbours], c.x, c.y, R, area, columns);
            normal_equations(columns, A, b);
            solve_normal_equations(A, b, columns.d, beta);
            accumulate_predictions(columns, beta, acc);
        }
        out.push_back(std::move(acc));
    }
    return out;
}

// The tiles' accumulations of one pass summed in tile order, each pixel's predictions over its
// weights (topped up to 1 with its own colour).
Planes gathered(const Planes& image, const std::vector<std::vector<TileAccumulation>>& tiles, size_t pass) {
    std::vector<double> colour(size_t(image.width) * image.height * 3, 0.0),
        weight(size_t(image.width) * image.height, 0.0);
    for (const std::vector<TileAccumulation>& tile : tiles) {
        const TileAccumulation& part = tile[pass];
        for (int y = part.area.y0; y < part.area.y1; ++y)
            for (int x = part.area.x0; x < part.area.x1; ++x) {
                const size_t from = size_t(y - part.area.y0) * part.area.width() + (x - part.area.x0);
                const size_t to = size_t(y) * image.width + x;
                for (int c = 0; c < 3; ++c) colour[to * 3 + c] += part.colour[from * 3 + c];
                weight[to] += part.weight[from];
            }
    }
    Planes result(image.width, image.height, 3);
    for (size_t i = 0; i < weight.size(); ++i) {
        const double own = 1.0 - weight[i];
        for (int c = 0; c < 3; ++c)
            result.values[i * 3 + c] =
                own > 0.0 ? float((colour[i * 3 + c] + own * image.values[i * 3 + c]) / (weight[i] + own))
                          : float(colour[i * 3 + c] / weight[i]);
    }
    return result;
}

}  // namespace

std::vector<Planes> collaborative_regressions(const Planes& image, const Planes& guide, const Planes& guide_variance,
                                              const Planes& features, int patch_radius, int search_radius,
                                              const std::vector<RegressionPass>& passes) {
    const TileGrid tiles(image.width, image.height, k_denoiser_tile);
    const FlatNeighbourhoods flat(image, guide, guide_variance, patch_radius, search_radius);
    std::vector<std::vector<TileAccumulation>> parts(tiles.count());
    parallel_for_index(0, tiles.count(), [&](int t) {
        parts[t] = regress_tile(image, guide, guide_variance, features, flat, patch_radius, search_radius, passes,
                                tile_rect(tiles, t));
    });
    std::vector<Planes> results;
    for (size_t pass = 0; pass < passes.size(); ++pass) results.push_back(gathered(image, parts, pass));
    return results;
}

}  // namespace pivol
