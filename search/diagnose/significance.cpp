#include "search/diagnose/significance.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fallrecon::diagnose {
namespace {

// Continued fraction of the incomplete beta (modified Lentz).
double beta_fraction(double a, double b, double x) {
    constexpr double tiny = 1e-300, eps = 1e-15;
    const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
    double c = 1.0, d = 1.0 - qab * x / qap;
    if (std::fabs(d) < tiny) d = tiny;
    d = 1.0 / d;
    double h = d;
    for (int m = 1; m <= 10000; ++m) {
        const double m2 = 2.0 * m;
        double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 + aa * d;
        if (std::fabs(d) < tiny) d = tiny;
        c = 1.0 + aa / c;
        if (std::fabs(c) < tiny) c = tiny;
        d = 1.0 / d;
        h *= d * c;
        aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 + aa * d;
        if (std::fabs(d) < tiny) d = tiny;
        c = 1.0 + aa / c;
        if (std::fabs(c) < tiny) c = tiny;
        d = 1.0 / d;
        const double delta = d * c;
        h *= delta;
        if (std::fabs(delta - 1.0) < eps) break;
    }
    return h;
}

}  // namespace

double incomplete_beta(double a, double b, double x) {
    if (!(a > 0.0 && b > 0.0)) throw std::invalid_argument("incomplete_beta: a and b must be > 0");
    if (x <= 0.0) return 0.0;
    if (x >= 1.0) return 1.0;
    const double log_front = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
    const double front = std::exp(log_front);
    // The fraction converges fast for x < (a + 1) / (a + b + 2); use the symmetry otherwise.
    if (x < (a + 1.0) / (a + b + 2.0)) return front * beta_fraction(a, b, x) / a;
    return 1.0 - front * beta_fraction(b, a, 1.0 - x) / b;
}

double f_upper_tail(double f, double d1, double d2) {
    if (!(f > 0.0)) return 1.0;
    // P(F > f) = I_{d2 / (d2 + d1 f)}(d2 / 2, d1 / 2).
    return incomplete_beta(0.5 * d2, 0.5 * d1, d2 / (d2 + d1 * f));
}

double normal_two_sided(double z) { return std::erfc(std::fabs(z) / std::sqrt(2.0)); }

double variance_inflation(double rho) {
    const double r = std::clamp(std::isfinite(rho) ? rho : 0.0, 0.0, 0.999);
    return (1.0 + r) / (1.0 - r);
}

FTest held_out_f_test(double gain, int k, double chi2_candidate, int n, double rho) {
    FTest out;
    out.autocorrelation = std::clamp(std::isfinite(rho) ? rho : 0.0, 0.0, 0.999);
    out.variance_inflation = variance_inflation(rho);
    out.effective_samples = n / out.variance_inflation;
    if (!(gain > 0.0) || k < 1 || n <= k || !(chi2_candidate > 0.0)) return out;
    // The noise left, in units of the channels' sigma, at least 1: held-out
    // channels that the model follows more closely than their sigma (a
    // prescribed, tracked joint angle: chi2 per sample 1.2e-5 on seed 004's
    // shoulder, measured) would otherwise make a negligible gain look significant.
    out.f = (gain / k) / std::max(1.0, chi2_candidate / n);
    out.p_value = f_upper_tail(out.f, k, n - k);
    out.p_value_autocorrelated =
        f_upper_tail(out.f / out.variance_inflation, k, std::max(1.0, out.effective_samples - k));
    return out;
}

double chi2_1_quantile(double p) {
    // X = Z^2: P(X > q) = P(|Z| > sqrt(q)); bisection on the normal tail.
    double lo = 0.0, hi = 40.0;
    for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (normal_two_sided(mid) > p ? lo : hi) = mid;
    }
    const double z = 0.5 * (lo + hi);
    return z * z;
}

TieTest tie_test(double chi2_a, double chi2_b, int n, double alpha) {
    TieTest out;
    out.threshold = chi2_1_quantile(alpha);
    const double best = std::min(chi2_a, chi2_b);
    if (n <= 0 || !(best > 0.0)) return out;
    out.scaled_difference = std::fabs(chi2_a - chi2_b) / (best / n);
    out.tied = out.scaled_difference < out.threshold;
    return out;
}

VuongTest vuong_test(const std::vector<double>& r2_a, const std::vector<double>& r2_b) {
    VuongTest out;
    const std::size_t n = std::min(r2_a.size(), r2_b.size());
    if (n < 2) return out;
    double sum = 0.0, sum2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const double d = r2_a[i] - r2_b[i];
        sum += d;
        sum2 += d * d;
    }
    const double mean = sum / n;
    const double var = std::max(0.0, sum2 / n - mean * mean);
    if (!(var > 0.0)) return out;  // identical fits: indistinguishable
    out.z = sum / (std::sqrt(static_cast<double>(n)) * std::sqrt(var));
    out.p_value = normal_two_sided(out.z);
    return out;
}

}  // namespace fallrecon::diagnose
