// Adding-doubling for the half-space (Prahl 1995, ch. 5 of Welch & van Gemert; van de Hulst 1980),
// azimuth-averaged (Fourier order m = 0: the only order that hemispherical totals under normal or
// uniform incidence involve).
//
// Discretisation. N Gauss-Legendre nodes mu_i with weights w_i on (0, 1] per hemisphere
// ("double Gauss"). Prahl's reflection and transmission matrices R_ij, T_ij act on radiance by
// his star product (A * B)_ij = sum_k A_ik c_k B_kj with c_k = 2 mu_k w_k, so that a Lambertian
// reflector of albedo rho has R_ij = rho and sum_k c_k = 1. Here they are carried in the
// symmetrised form r = C^1/2 R C^1/2, t = C^1/2 T C^1/2 (C = diag c), in which the star
// product is the plain matrix product; then
//   URU = sum_ij c_i R_ij c_j = v^T r v,  UR1 = sum_i c_i R(mu_i, 1),  v_i = sqrt(c_i)
// (Prahl's total reflection for collimated and for diffuse incidence).
//
// Phase function. The azimuth average of p(cos theta) = sum_l (2l+1) chi_l P_l(cos theta) / 4 pi
// is, by the addition theorem, sum_l (2l+1) chi_l P_l(mu) P_l(mu') / 4 pi; h = 4 pi times it, so
// that (1/2) int_{-1}^{1} h(mu, mu') dmu' = 1. For HG chi_l = g^l. The series is truncated at 2N
// terms with the delta-M method (Wiscombe 1977, J. Atmos. Sci. 34:1408): the forward
// peak f = chi_{2N} = g^{2N} is taken out as unscattered light, chi'_l = (g^l - f)/(1 - f),
// a' = a (1 - f)/(1 - a f), tau' = (1 - a f) tau. A half-space is unchanged by the depth scaling,
// so only a' and chi' enter. Double-Gauss with N nodes integrates polynomials of degree 2N - 1
// exactly on each hemisphere, so the truncated h conserves energy exactly in the discrete
// system; the columns are still renormalised (as Prahl renormalises his redistribution matrix),
// so that rounding cannot make a conservative medium create or lose light over many doublings.
//
// Thin layer. The infinitesimal generator (Prahl; van de Hulst 1980):
//   R_ij = a d h(-mu_i, mu_j) / (4 mu_i mu_j),
//   T_ij = a d h(mu_i, mu_j) / (4 mu_i mu_j) + delta_ij (1 - d/mu_i) / c_i,
// exact to first order in d, for a starting thickness d small enough against the smallest mu
// that the O(d/mu) error is negligible (Prahl's diamond initialisation would allow thicker
// starts; doublings are cheap, so thin starts are simpler). With 1 - d/mu_i (rather than the
// exponential) the thin layer conserves energy exactly when a' = 1, which the doubling then
// preserves. The unscattered part is kept apart as diag(D_i) with its complement 1 - D_i tracked
// separately: D_i = 1 - d/mu_i held as a double near 1 would lose most digits of d/mu_i, which
// hold the extinction, and every doubling would square that error into the next layer.
//
// Doubling (van de Hulst 1980; Prahl's doubling equations), for a layer that is the
// same seen from either side:
//   r2 = r + t (I - r r)^-1 r t,    t2 = t (I - r r)^-1 t.
// With t = D + s, t2 = D^2 + s2 and, since (I - r r)^-1 = I + (I - r r)^-1 r r and r commutes
// with (I - r r)^-1,
//   Z = (I - r r)^-1 t,  W = r Z,  r2 = r + t W,  s2 = D s + s D + s s + t r W.
//
// Normal incidence. mu0 = 1 is not a Gauss node; its column is carried beside the matrices as
// the response to a collimated beam u0 = delta(mu - mu0)/(2 mu0): rho0 = C^1/2 R(., mu0) and
// tau0 = C^1/2 T_diffuse(., mu0), with unscattered transmission e0. Adding two layers (downward
// and upward fields between them; same algebra as van de Hulst's) gives
//   u = (I - r r)^-1 (e0 rho0 + r tau0),  rho0' = rho0 + t u,  tau0' = e0 tau0 + t (tau0 + r u),
//   e0' = e0^2,
// i.e. what an extra node of zero weight at mu = 1 would carry, without that node feeding back
// into the quadrature.
//
// Depth. Each doubling doubles tau. The loop stops when the total transmission (diffuse and
// normal incidence, unscattered included) is below 1e-13, after which further depth changes R by
// about its square; or at a scaled depth of 2^30, where a conservative (albedo 1) half-space,
// whose transmission falls only as 1/tau, is within about 4/(3 (1 - g') tau) of R = 1.
#include "core/media/slab_reflectance.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/base/math.h"
#include "core/base/parallel.h"

namespace pivol {

namespace {

using Matrix = std::vector<double>;  // n x n, row-major

constexpr double k_transmission_done = 1e-13;
constexpr double k_max_depth = 1073741824.0;  // 2^30, scaled optical depth
// The starting thickness, relative to the smallest node: the generator's O(d/mu) error.
constexpr double k_start_over_mu_min = 1e-9;

// c = a b.
void multiply(const Matrix& a, const Matrix& b, Matrix& c, int n) {
    std::fill(c.begin(), c.end(), 0.0);
    for (int i = 0; i < n; ++i) {
        double* ci = &c[std::size_t(i) * n];
        for (int k = 0; k < n; ++k) {
            const double aik = a[std::size_t(i) * n + k];
            const double* bk = &b[std::size_t(k) * n];
            for (int j = 0; j < n; ++j) ci[j] += aik * bk[j];
        }
    }
}

// y = a x.
void multiply_vector(const Matrix& a, const std::vector<double>& x, std::vector<double>& y, int n) {
    for (int i = 0; i < n; ++i) {
        const double* ai = &a[std::size_t(i) * n];
        double sum = 0.0;
        for (int j = 0; j < n; ++j) sum += ai[j] * x[j];
        y[i] = sum;
    }
}

// In-place LU with partial pivoting (row swaps recorded in order, as LAPACK's getrf does).
// I - r r is symmetric positive definite in exact arithmetic (the eigenvalues of r lie in
// [0, 1) for any layer that lets some light through or absorbs some), so no pivot vanishes.
void lu_factor(Matrix& a, std::vector<int>& pivot, int n) {
    for (int k = 0; k < n; ++k) {
        int p = k;
        for (int i = k + 1; i < n; ++i)
            if (std::abs(a[std::size_t(i) * n + k]) > std::abs(a[std::size_t(p) * n + k])) p = i;
        pivot[k] = p;
        if (p != k)
            for (int j = 0; j < n; ++j) std::swap(a[std::size_t(k) * n + j], a[std::size_t(p) * n + j]);
        const double inv = 1.0 / a[std::size_t(k) * n + k];
        for (int i = k + 1; i < n; ++i) {
            double* ai = &a[std::size_t(i) * n];
            const double* ak = &a[std::size_t(k) * n];
            const double l = ai[k] *= inv;
            for (int j = k + 1; j < n; ++j) ai[j] -= l * ak[j];
        }
    }
}

// Solves A X = B in place for the n x m row-major B, from lu_factor's output; row operations
// on whole rows of B, so the inner loops run along memory.
void lu_solve(const Matrix& lu, const std::vector<int>& pivot, int n, double* b, int m) {
    for (int k = 0; k < n; ++k)
        if (pivot[k] != k)
            for (int j = 0; j < m; ++j) std::swap(b[std::size_t(k) * m + j], b[std::size_t(pivot[k]) * m + j]);
    for (int i = 0; i < n; ++i)
        for (int k = 0; k < i; ++k) {
            const double l = lu[std::size_t(i) * n + k];
            for (int j = 0; j < m; ++j) b[std::size_t(i) * m + j] -= l * b[std::size_t(k) * m + j];
        }
    for (int i = n - 1; i >= 0; --i) {
        for (int k = i + 1; k < n; ++k) {
            const double u = lu[std::size_t(i) * n + k];
            for (int j = 0; j < m; ++j) b[std::size_t(i) * m + j] -= u * b[std::size_t(k) * m + j];
        }
        const double inv = 1.0 / lu[std::size_t(i) * n + i];
        for (int j = 0; j < m; ++j) b[std::size_t(i) * m + j] *= inv;
    }
}

// P_n(x) and its derivative, by the three-term recurrence.
std::pair<double, double> legendre_and_derivative(int n, double x) {
    double p0 = 1.0, p1 = x;
    for (int l = 2; l <= n; ++l) {
        const double p2 = ((2 * l - 1) * x * p1 - (l - 1) * p0) / l;
        p0 = p1;
        p1 = p2;
    }
    return {p1, n * (x * p1 - p0) / (x * x - 1.0)};
}

// n-point Gauss-Legendre on (0, 1): Newton on P_n from the usual cosine guess.
void gauss_legendre_unit(int n, std::vector<double>& mu, std::vector<double>& w) {
    mu.assign(n, 0.0);
    w.assign(n, 0.0);
    for (int i = 0; i < (n + 1) / 2; ++i) {
        double x = std::cos(k_pi * (i + 0.75) / (n + 0.5));
        for (int iter = 0; iter < 100; ++iter) {
            const auto [p, dp] = legendre_and_derivative(n, x);
            const double dx = p / dp;
            x -= dx;
            if (std::abs(dx) < 1e-16) break;
        }
        // P_n' at the converged node, for the weight.
        const double dp = legendre_and_derivative(n, x).second;
        const double weight = 2.0 / ((1.0 - x * x) * dp * dp);
        // x is the i-th largest root on (-1, 1); map both it and its mirror to (0, 1).
        mu[n - 1 - i] = 0.5 * (1.0 + x);
        mu[i] = 0.5 * (1.0 - x);
        w[n - 1 - i] = w[i] = 0.5 * weight;
    }
}

// Everything that depends on g and N only, so that an inversion builds it once.
class HalfSpace {
public:
    HalfSpace(double g, int n) : m_n(n) {
        gauss_legendre_unit(n, m_mu, m_w);
        const int terms = 2 * n;
        m_f = std::pow(g, terms);
        // chi'_l (2l + 1): the delta-M moments (Wiscombe 1977), with their l-weights.
        std::vector<double> moment(terms);
        double gl = 1.0;
        for (int l = 0; l < terms; ++l, gl *= g) moment[l] = (2 * l + 1) * (gl - m_f) / (1.0 - m_f);
        // P_l at every node; P_l(1) = 1 for the normal-incidence column.
        std::vector<double> legendre(std::size_t(n) * terms);
        for (int i = 0; i < n; ++i) {
            double* p = &legendre[std::size_t(i) * terms];
            p[0] = 1.0;
            if (terms > 1) p[1] = m_mu[i];
            for (int l = 1; l + 1 < terms; ++l) p[l + 1] = ((2 * l + 1) * m_mu[i] * p[l] - l * p[l - 1]) / (l + 1);
        }
        // h(mu_i, mu_j) same hemisphere (transmission) and h(-mu_i, mu_j) (reflection):
        // P_l(-x) = (-1)^l P_l(x).
        Matrix h_plus(std::size_t(n) * n), h_minus(std::size_t(n) * n);
        std::vector<double> h0_plus(n), h0_minus(n);
        for (int i = 0; i < n; ++i) {
            const double* pi = &legendre[std::size_t(i) * terms];
            for (int j = 0; j < n; ++j) {
                const double* pj = &legendre[std::size_t(j) * terms];
                double even = 0.0, odd = 0.0;
                for (int l = 0; l < terms; ++l) (l % 2 == 0 ? even : odd) += moment[l] * pi[l] * pj[l];
                h_plus[std::size_t(i) * n + j] = even + odd;
                h_minus[std::size_t(i) * n + j] = even - odd;
            }
            double even = 0.0, odd = 0.0;
            for (int l = 0; l < terms; ++l) (l % 2 == 0 ? even : odd) += moment[l] * pi[l];
            h0_plus[i] = even + odd;
            h0_minus[i] = even - odd;
        }
        // Renormalise every incident column: (1/2) sum_i w_i (h(mu_i, mu_j) + h(-mu_i, mu_j)) = 1.
        for (int j = 0; j < n; ++j) {
            double sum = 0.0;
            for (int i = 0; i < n; ++i)
                sum += m_w[i] * (h_plus[std::size_t(i) * n + j] + h_minus[std::size_t(i) * n + j]);
            const double scale = 2.0 / sum;
            for (int i = 0; i < n; ++i) {
                h_plus[std::size_t(i) * n + j] *= scale;
                h_minus[std::size_t(i) * n + j] *= scale;
            }
        }
        {
            double sum = 0.0;
            for (int i = 0; i < n; ++i) sum += m_w[i] * (h0_plus[i] + h0_minus[i]);
            const double scale = 2.0 / sum;
            for (int i = 0; i < n; ++i) {
                h0_plus[i] *= scale;
                h0_minus[i] *= scale;
            }
        }
        // The generator per unit a' d in the symmetrised form:
        //   sqrt(c_i c_j) h / (4 mu_i mu_j) = h sqrt(w_i w_j) / (2 sqrt(mu_i mu_j)),
        // and for mu0 = 1, sqrt(c_i) h(., 1) / (4 mu_i).
        m_sqrt_c.resize(n);
        for (int i = 0; i < n; ++i) m_sqrt_c[i] = std::sqrt(2.0 * m_mu[i] * m_w[i]);
        m_gen_plus.resize(std::size_t(n) * n);
        m_gen_minus.resize(std::size_t(n) * n);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                const double geom = std::sqrt(m_w[i] * m_w[j] / (m_mu[i] * m_mu[j])) / 2.0;
                m_gen_plus[std::size_t(i) * n + j] = geom * h_plus[std::size_t(i) * n + j];
                m_gen_minus[std::size_t(i) * n + j] = geom * h_minus[std::size_t(i) * n + j];
            }
        m_gen0_plus.resize(n);
        m_gen0_minus.resize(n);
        for (int i = 0; i < n; ++i) {
            m_gen0_plus[i] = m_sqrt_c[i] * h0_plus[i] / (4.0 * m_mu[i]);
            m_gen0_minus[i] = m_sqrt_c[i] * h0_minus[i] / (4.0 * m_mu[i]);
        }
        // A power of two, so that depths stay exact under doubling.
        m_start = std::exp2(std::floor(std::log2(k_start_over_mu_min * m_mu[0])));
    }

    SemiInfiniteReflectance solve(double albedo) const {
        const int n = m_n;
        const std::size_t nn = std::size_t(n) * n;
        // Delta-M scaled albedo (Wiscombe 1977); exactly 1 when albedo is 1.
        const double a = albedo == 1.0 ? 1.0 : albedo * (1.0 - m_f) / (1.0 - albedo * m_f);
        if (!(a > 0.0)) return {0.0, 0.0};
        const double d = m_start;

        Matrix r(nn), s(nn), t(nn), rr(nn), z(nn), w(nn), tw(nn), rw(nn), trw(nn), ss(nn);
        std::vector<int> pivot(n);
        std::vector<double> dir(n), dir_c(n);  // D_i and 1 - D_i
        std::vector<double> rho0(n), tau0(n), rhs(n), u(n), tmp(n), tmp2(n);
        for (std::size_t k = 0; k < nn; ++k) {
            r[k] = a * d * m_gen_minus[k];
            s[k] = a * d * m_gen_plus[k];
        }
        for (int i = 0; i < n; ++i) {
            dir_c[i] = d / m_mu[i];
            dir[i] = 1.0 - dir_c[i];
            rho0[i] = a * d * m_gen0_minus[i];
            tau0[i] = a * d * m_gen0_plus[i];
        }
        double e0_c = d, e0 = 1.0 - d;

        for (double depth = d; depth < k_max_depth; depth *= 2.0) {
            // t = D + s; I - r r, factored.
            t = s;
            for (int i = 0; i < n; ++i) t[std::size_t(i) * n + i] += dir[i];
            multiply(r, r, rr, n);
            for (std::size_t k = 0; k < nn; ++k) rr[k] = -rr[k];
            for (int i = 0; i < n; ++i) rr[std::size_t(i) * n + i] += 1.0;
            lu_factor(rr, pivot, n);
            // Normal-incidence column first: it needs the old r, t.
            multiply_vector(r, tau0, tmp, n);
            for (int i = 0; i < n; ++i) rhs[i] = e0 * rho0[i] + tmp[i];
            u = rhs;
            lu_solve(rr, pivot, n, u.data(), 1);
            multiply_vector(t, u, tmp, n);   // t u
            multiply_vector(r, u, tmp2, n);  // r u
            for (int i = 0; i < n; ++i) tmp2[i] += tau0[i];
            for (int i = 0; i < n; ++i) rho0[i] += tmp[i];
            multiply_vector(t, tmp2, tmp, n);  // t (tau0 + r u)
            for (int i = 0; i < n; ++i) tau0[i] = e0 * tau0[i] + tmp[i];
            // The matrices.
            z = t;
            lu_solve(rr, pivot, n, z.data(), n);
            multiply(r, z, w, n);
            multiply(t, w, tw, n);
            multiply(r, w, rw, n);
            multiply(t, rw, trw, n);
            multiply(s, s, ss, n);
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j) {
                    const std::size_t k = std::size_t(i) * n + j;
                    s[k] = (dir[i] + dir[j]) * s[k] + ss[k] + trw[k];
                }
            for (std::size_t k = 0; k < nn; ++k) r[k] += tw[k];
            // D^2, each from whichever of D and 1 - D holds its digits.
            auto square = [](double& v, double& v_c) {
                if (v_c < 0.5) {
                    v_c = v_c * (2.0 - v_c);
                    v = 1.0 - v_c;
                } else {
                    v = v * v;
                    v_c = 1.0 - v;
                }
            };
            for (int i = 0; i < n; ++i) square(dir[i], dir_c[i]);
            square(e0, e0_c);

            // Total transmission out of the bottom, unscattered included.
            double uti = e0;
            for (int i = 0; i < n; ++i) uti += m_sqrt_c[i] * tau0[i];
            double utu = 0.0;
            for (int i = 0; i < n; ++i) {
                utu += m_sqrt_c[i] * m_sqrt_c[i] * dir[i];
                double row = 0.0;
                for (int j = 0; j < n; ++j) row += s[std::size_t(i) * n + j] * m_sqrt_c[j];
                utu += m_sqrt_c[i] * row;
            }
            if (utu < k_transmission_done && uti < k_transmission_done) break;
        }

        SemiInfiniteReflectance out{0.0, 0.0};
        for (int i = 0; i < n; ++i) {
            out.normal += m_sqrt_c[i] * rho0[i];
            double row = 0.0;
            for (int j = 0; j < n; ++j) row += r[std::size_t(i) * n + j] * m_sqrt_c[j];
            out.diffuse += m_sqrt_c[i] * row;
        }
        return out;
    }

private:
    int m_n;
    double m_f = 0.0;      // delta-M truncated forward fraction
    double m_start = 0.0;  // starting thickness (scaled optical depth)
    std::vector<double> m_mu, m_w, m_sqrt_c;
    Matrix m_gen_plus, m_gen_minus;                 // thin-layer transmission / reflection per a' d
    std::vector<double> m_gen0_plus, m_gen0_minus;  // the same for incidence along mu0 = 1
};

void check_g(double g) {
    if (!(g > -1.0 && g < 1.0))
        throw std::invalid_argument("slab reflectance: g must lie in (-1, 1), got " + std::to_string(g));
}

void check_albedo(double albedo) {
    if (!(albedo >= 0.0 && albedo <= 1.0))
        throw std::invalid_argument("slab reflectance: albedo must lie in [0, 1], got " + std::to_string(albedo));
}

}  // namespace

SemiInfiniteReflectance semi_infinite_reflectance(double albedo, double g, int quadrature_points) {
    check_albedo(albedo);
    check_g(g);
    if (quadrature_points < 2 || quadrature_points > 256)
        throw std::invalid_argument("slab reflectance: quadrature points must lie in [2, 256]");
    return HalfSpace(g, quadrature_points).solve(albedo);
}

double semi_infinite_diffuse_reflectance(double albedo, double g) {
    return semi_infinite_reflectance(albedo, g).diffuse;
}

double semi_infinite_normal_reflectance(double albedo, double g) { return semi_infinite_reflectance(albedo, g).normal; }

// Brent's method (zeroin) on x = sqrt(1 - albedo): near albedo 1 the reflectance behaves like
// 1 - k sqrt(1 - albedo), which is smooth in x, so the interpolation steps converge quickly over
// the whole range; bisection steps keep it safe where they do not.
double albedo_for_diffuse_reflectance(double reflectance, double g) {
    if (!(reflectance >= 0.0 && reflectance < 1.0))
        throw std::invalid_argument("slab reflectance: diffuse reflectance must lie in [0, 1), got " +
                                    std::to_string(reflectance));
    check_g(g);
    if (reflectance == 0.0) return 0.0;
    const HalfSpace half_space(g, k_slab_quadrature_points);
    auto f = [&](double x) { return half_space.solve(std::max(0.0, 1.0 - x * x)).diffuse - reflectance; };

    // f is decreasing in x: f(0) = R(1) - reflectance > 0 unless reflectance is within the
    // depth cap of 1; f(1) = -reflectance < 0.
    double a = 0.0, fa = f(a);
    double b = 1.0, fb = -reflectance;
    if (fa <= 0.0) return 1.0;
    const double tol = 1e-12;  // in x; |d albedo| = 2 x |dx|
    const double eps = std::numeric_limits<double>::epsilon();
    double c = a, fc = fa, step = b - a, prev_step = step;
    for (int iter = 0; iter < 200; ++iter) {
        if ((fb > 0.0) == (fc > 0.0)) {
            c = a;
            fc = fa;
            step = prev_step = b - a;
        }
        if (std::abs(fc) < std::abs(fb)) {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        const double tol1 = 2.0 * eps * std::abs(b) + 0.5 * tol;
        const double xm = 0.5 * (c - b);
        if (std::abs(xm) <= tol1 || fb == 0.0) break;
        if (std::abs(prev_step) >= tol1 && std::abs(fa) > std::abs(fb)) {
            // Inverse quadratic interpolation, or secant when only two points are distinct.
            const double s = fb / fa;
            double p, q;
            if (a == c) {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                const double qa = fa / fc, rb = fb / fc;
                p = s * (2.0 * xm * qa * (qa - rb) - (b - a) * (rb - 1.0));
                q = (qa - 1.0) * (rb - 1.0) * (s - 1.0);
            }
            if (p > 0.0) q = -q;
            p = std::abs(p);
            if (2.0 * p < std::min(3.0 * xm * q - std::abs(tol1 * q), std::abs(prev_step * q))) {
                prev_step = step;
                step = p / q;
            } else {
                step = xm;
                prev_step = step;
            }
        } else {
            step = xm;
            prev_step = step;
        }
        a = b;
        fa = fb;
        b += std::abs(step) > tol1 ? step : std::copysign(tol1, xm);
        fb = f(b);
    }
    return std::clamp(1.0 - b * b, 0.0, 1.0);
}

DiffuseReflectanceInverse::DiffuseReflectanceInverse(double g) : m_reflectance(129) {
    check_g(g);
    const HalfSpace half_space(g, k_slab_quadrature_points);
    const int n = int(m_reflectance.size());
    parallel_for_index(0, n, [&](int i) {
        const double x = double(i) / (n - 1);
        m_reflectance[i] = i == n - 1 ? 0.0 : half_space.solve(1.0 - x * x).diffuse;
    });
}

double DiffuseReflectanceInverse::albedo(double reflectance) const {
    if (!(reflectance >= 0.0 && reflectance < 1.0))
        throw std::invalid_argument("slab reflectance: diffuse reflectance must lie in [0, 1), got " +
                                    std::to_string(reflectance));
    if (reflectance >= m_reflectance.front()) return 1.0;
    // The first table point at or below the reflectance (the table decreases).
    const auto below = std::lower_bound(m_reflectance.begin(), m_reflectance.end(), reflectance, std::greater<>());
    const size_t i = size_t(below - m_reflectance.begin());
    const double r0 = m_reflectance[i - 1], r1 = m_reflectance[i];
    const double x = (double(i - 1) + (r0 - reflectance) / (r0 - r1)) / double(m_reflectance.size() - 1);
    return std::clamp(1.0 - x * x, 0.0, 1.0);
}

}  // namespace pivol
