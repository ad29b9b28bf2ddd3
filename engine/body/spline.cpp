#include "body/spline.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace fallrecon {

std::string spline_knots_problem(std::span<const double> x, std::span<const double> y) {
    if (x.size() < 2) return "at least 2 spline knots";
    if (x.size() != y.size()) return "as many knot torques as knot angles";
    for (std::size_t i = 0; i < x.size(); ++i) {
        if (!std::isfinite(x[i]) || !std::isfinite(y[i])) return "finite knot angles and torques";
        if (i > 0 && !(x[i] > x[i - 1])) return "strictly increasing knot angles";
    }
    return "";
}

namespace {

// Second derivatives at the knots of the natural spline: the usual
// tridiagonal system for the interior knots, solved by forward elimination
// and back substitution (the system is diagonally dominant, so no pivoting).
// m, diag and rhs have x.size() entries each; the caller owns the storage so
// that the per-step evaluation in the engine allocates nothing.
void natural_second_derivatives(std::span<const double> x, std::span<const double> y, std::span<double> m,
                                std::span<double> diag, std::span<double> rhs) {
    const std::size_t n = x.size();
    std::fill(m.begin(), m.end(), 0.0);
    if (n < 3) return;
    for (std::size_t i = 1; i + 1 < n; ++i) {
        const double h_left = x[i] - x[i - 1];
        const double h_right = x[i + 1] - x[i];
        diag[i] = 2.0 * (h_left + h_right);
        rhs[i] = 6.0 * ((y[i + 1] - y[i]) / h_right - (y[i] - y[i - 1]) / h_left);
    }
    // Row i: h_left*m[i-1] + diag*m[i] + h_right*m[i+1] = rhs, with m[0] = m[n-1] = 0.
    for (std::size_t i = 2; i + 1 < n; ++i) {
        const double h_left = x[i] - x[i - 1];
        const double factor = h_left / diag[i - 1];
        diag[i] -= factor * h_left;  // the row above's super-diagonal is its h_right == this h_left
        rhs[i] -= factor * rhs[i - 1];
    }
    for (std::size_t i = n - 2; i >= 1; --i) {
        const double h_right = x[i + 1] - x[i];
        m[i] = (rhs[i] - h_right * m[i + 1]) / diag[i];
    }
}

// Knot counts up to this use stack storage; published curves have tens of knots.
constexpr std::size_t kStackKnots = 128;

void check_knots(std::span<const double> x, std::span<const double> y) {
    if (const std::string problem = spline_knots_problem(x, y); !problem.empty()) {
        throw std::invalid_argument("natural cubic spline needs " + problem);
    }
}

}  // namespace

std::vector<double> natural_spline_second_derivatives(std::span<const double> x, std::span<const double> y) {
    check_knots(x, y);
    const std::size_t n = x.size();
    std::vector<double> m(n), diag(n), rhs(n);
    natural_second_derivatives(x, y, m, diag, rhs);
    return m;
}

SplineSample evaluate_natural_cubic_spline(std::span<const double> x, std::span<const double> y, double at) {
    check_knots(x, y);
    const std::size_t n = x.size();
    std::array<double, 3 * kStackKnots> stack{};
    std::vector<double> heap;
    std::span<double> storage(stack);
    if (n > kStackKnots) {
        heap.resize(3 * n);
        storage = heap;
    }
    const std::span<double> m = storage.subspan(0, n);
    natural_second_derivatives(x, y, m, storage.subspan(n, n), storage.subspan(2 * n, n));
    return evaluate_natural_cubic_spline(x, y, m, at);
}

SplineSample evaluate_natural_cubic_spline(std::span<const double> x, std::span<const double> y,
                                           std::span<const double> m, double at) {
    const std::size_t n = x.size();
    auto slope_at_knot = [&](std::size_t segment, bool right_end) {
        const double h = x[segment + 1] - x[segment];
        const double secant = (y[segment + 1] - y[segment]) / h;
        return right_end ? secant + h * (m[segment] + 2.0 * m[segment + 1]) / 6.0
                         : secant - h * (2.0 * m[segment] + m[segment + 1]) / 6.0;
    };
    if (at <= x[0]) {
        const double slope = slope_at_knot(0, false);
        return {y[0] + slope * (at - x[0]), slope};
    }
    if (at >= x[n - 1]) {
        const double slope = slope_at_knot(n - 2, true);
        return {y[n - 1] + slope * (at - x[n - 1]), slope};
    }
    const auto upper = std::upper_bound(x.begin(), x.end(), at);
    const std::size_t i = static_cast<std::size_t>(upper - x.begin()) - 1;
    const double h = x[i + 1] - x[i];
    const double a = (x[i + 1] - at) / h;  // weight of the left knot
    const double b = 1.0 - a;
    const double value = a * y[i] + b * y[i + 1] + ((a * a * a - a) * m[i] + (b * b * b - b) * m[i + 1]) * h * h / 6.0;
    const double slope = (y[i + 1] - y[i]) / h + ((1.0 - 3.0 * a * a) * m[i] + (3.0 * b * b - 1.0) * m[i + 1]) * h / 6.0;
    return {value, slope};
}

}  // namespace fallrecon
