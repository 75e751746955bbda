// Collaborative first-order regression (Bitterli, Rousselle, Moon, Iglesias-Guitian, Adler,
// Mitchell, Jarosz and Novák 2016, "Nonlinearly weighted first-order regression for denoising
// Monte Carlo renderings", section 5.2; docs/physics.md 14): around every pixel p, the colour of its window
// is fitted by weighted least squares as an affine function of the pixel offset and of the
// features' differences from p's, the weights being NL-means weights on a guide
// (nl_means.h); the fit then predicts the colour of every pixel of the window, and each pixel's
// result is the weighted mean of the predictions of all windows it lies in.
#pragma once
#include "core/denoise/nl_means.h"
#include "core/denoise/planes.h"

namespace pivol {

// One regression: NL-means weights of bandwidth k, in the windows around the pixels whose
// coordinates are both multiples of `centre_stride` (1: every pixel).
struct RegressionPass {
    float k;
    int centre_stride;
};

// `image` (RGB) regressed on `features` (any channels) once per pass, with weights from `guide`
// and its `guide_variance` (RGB), whose NL-means distances the passes share. A pixel whose
// weights from all windows sum to less than 1 (its own window's weight of itself: sparse windows
// that all but ignore an outlier) is topped up to 1 with its own colour, so that sparse windows
// do not erase what its own would keep. Parallel over tiles, each accumulating into its own
// buffer, gathered in tile order: the result does not depend on the number of threads.
std::vector<Planes> collaborative_regressions(const Planes& image, const Planes& guide, const Planes& guide_variance,
                                              const Planes& features, int patch_radius, int search_radius,
                                              const std::vector<RegressionPass>& passes);

inline Planes collaborative_regression(const Planes& image, const Planes& guide, const Planes& guide_variance,
                                       const Planes& features, const NlMeansWindow& window, int centre_stride) {
    return collaborative_regressions(image, guide, guide_variance, features, window.patch_radius, window.search_radius,
                                     {{window.k, centre_stride}})
        .front();
}

// The weighted least-squares coefficients beta minimising sum_i w_i |X_i beta - y_i|^2, from the
// normal equations A beta = b (A = X^T W X, d x d, row-major; b = X^T W Y, d x 3): a Cholesky
// factorisation of A scaled to a unit diagonal, in which a variable whose pivot falls below
// `drop` (collinear with the ones before it, or constant over the window) is left out (its
// coefficient 0). Exposed for its test.
void solve_normal_equations(std::vector<double>& A, std::vector<double>& b, int d, std::vector<double>& beta,
                            double drop = 1e-6);

}  // namespace pivol
