#pragma once
// Evaluating a passive law with its hard stop. The formulas (and why they are
// shaped as they are) are in docs/passive-laws.md.

#include <span>
#include <string>

#include "fallrecon/passive_law.hpp"

namespace fallrecon {

// q_rad is the DOF's own angle; inputs_rad holds the angles the law names in
// ExponentialSumLaw::inputs (inputs_rad[0] == q_rad), in fallrecon's sign
// convention. Laws without coupling ignore inputs_rad. For a coupled law the
// own angle is always taken from q_rad, and inputs missing from inputs_rad
// count as 0 (the standing pose).
// The result includes the hard stop beyond `range` and the law's offset.
// Torque and stiffness are finite for every finite q_rad and inputs.
// spline_second_derivatives: for a SplineLaw, its knots' second derivatives
// solved once (natural_spline_second_derivatives, body/spline.hpp) so that a
// per-step caller does not solve them on every call; empty: solved here.
LawSample evaluate_law(const PassiveLaw& law, const DofRange& range, double q_rad,
                       std::span<const double> inputs_rad = {}, std::span<const double> spline_second_derivatives = {});

// The curve alone: no hard stop, no offset. Throws std::invalid_argument for
// a malformed curve (see law_problem).
LawSample evaluate_curve(const LawCurve& curve, double q_rad, std::span<const double> inputs_rad = {},
                         std::span<const double> spline_second_derivatives = {});

bool is_linear(const PassiveLaw& law);

// "" when the law can be evaluated, else what a valid law looks like (for
// the JSON reader's error messages): spline knots, exponential inputs/terms
// sizes, inputs[0] == "self", stop ramp > 0, factor > 1, stiffnesses >= 0.
std::string law_problem(const PassiveLaw& law);

// The exponent arguments of an ExponentialSumLaw are clamped to this value
// (e^30 ~ 1e13 N·m, far above any in-range torque) so that wild coupled
// inputs cannot overflow; past the clamp the term is constant.
inline constexpr double kMaxExponentArgument = 30.0;

// Distances past a limit are capped here (radians) before the stop's linear
// continuation, which only guarantees finite output for absurd angles.
inline constexpr double kMaxStopDistanceRad = 1.0e6;

}  // namespace fallrecon
