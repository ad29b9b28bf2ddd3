#pragma once
// Natural cubic spline through a few knots, evaluated with its slope. Small
// enough to solve the knot system on every call (O(n), no cache), so a
// SplineLaw stays a plain immutable description; a caller that evaluates the
// same knots every step (the engine's joint laws) solves it once and passes
// the second derivatives in, with bit-identical results.

#include <span>
#include <string>
#include <vector>

namespace fallrecon {

struct SplineSample {
    double value = 0.0;
    double slope = 0.0;  // d value / d x
};

// Natural cubic spline (zero second derivative at both end knots) through
// (x[i], y[i]); beyond the end knots it continues linearly with the end
// slope, so value and slope stay continuous everywhere. x must be strictly
// increasing with at least 2 knots and y of the same size (see
// spline_knots_problem); otherwise std::invalid_argument is thrown.
SplineSample evaluate_natural_cubic_spline(std::span<const double> x, std::span<const double> y, double at);

// The spline's second derivatives at the knots (what the call above solves
// for); throws std::invalid_argument like it.
std::vector<double> natural_spline_second_derivatives(std::span<const double> x, std::span<const double> y);

// The same spline from its second derivatives m (one per knot, from
// natural_spline_second_derivatives of the same knots); no checks.
SplineSample evaluate_natural_cubic_spline(std::span<const double> x, std::span<const double> y,
                                           std::span<const double> m, double at);

// "" when the knots are usable, else what a valid set of knots looks like.
std::string spline_knots_problem(std::span<const double> x, std::span<const double> y);

}  // namespace fallrecon
