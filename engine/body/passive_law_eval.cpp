#include "body/passive_law_eval.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <type_traits>

#include "body/spline.hpp"

namespace fallrecon {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

LawSample evaluate_linear(const LinearLaw& law, double q) {
    const double k = q < 0.0 ? law.k_negative_Nm_per_rad : law.k_positive_Nm_per_rad;
    return {-k * q, k};
}

LawSample evaluate_spline(const SplineLaw& law, double q, std::span<const double> second_derivatives) {
    const SplineSample s =
        second_derivatives.size() == law.angles_rad.size() && law.torques_Nm.size() == law.angles_rad.size()
            ? evaluate_natural_cubic_spline(law.angles_rad, law.torques_Nm, second_derivatives, q)
            : evaluate_natural_cubic_spline(law.angles_rad, law.torques_Nm, q);
    return {s.value, -s.slope};
}

LawSample evaluate_exponential(const ExponentialSumLaw& law, double q, std::span<const double> inputs) {
    const double unit = law.degrees ? kDegPerRad : 1.0;
    auto input_sign = [&](std::size_t j) { return j < law.input_signs.size() ? law.input_signs[j] : 1.0; };
    auto published_angle = [&](std::size_t j) {
        const double fallrecon_angle = j == 0 ? q : (j < inputs.size() ? inputs[j] : 0.0);
        return fallrecon_angle * input_sign(j) * unit;
    };
    double torque = law.constant_Nm;
    double slope_own = 0.0;  // d published torque / d q (fallrecon radians)
    for (const ExponentialTerm& term : law.terms) {
        double argument = term.a;
        for (std::size_t j = 0; j < term.b.size(); ++j) argument += term.b[j] * published_angle(j);
        const bool clamped = argument > kMaxExponentArgument;
        const double e = std::exp(clamped ? kMaxExponentArgument : argument);
        torque += term.sign * e;
        if (!clamped && !term.b.empty()) slope_own += term.sign * e * term.b[0] * input_sign(0) * unit;
    }
    return {law.output_sign * torque, -law.output_sign * slope_own};
}

// The stop, in "restoring" coordinates: d >= 0 is the distance past the
// limit, g the torque magnitude pushing back into the range. Since
// g = sigma*tau and d = -sigma*(q - limit) with sigma = +1 at the lower and
// -1 at the upper limit, dg/dd equals the stiffness -dtau/dq on both sides.
struct StopSample {
    double g = 0.0;
    double dg_dd = 0.0;
};

// Linear laws: the stiffness rises from the law's k_L to K with a smoothstep
// s(u) = 3u^2 - 2u^3 over u = d/ramp in [0, 1] and stays K beyond; g is its
// integral, so torque is C2 and stiffness C1.
StopSample linear_stop(double g0, double k_limit, const HardStop& stop, double d) {
    const double r = stop.ramp_rad;
    const double k_stop = stop.stop_stiffness_Nm_per_rad;
    if (d >= r) {
        const double g_ramp_end = g0 + k_limit * r + (k_stop - k_limit) * r * 0.5;
        return {g_ramp_end + k_stop * (d - r), k_stop};
    }
    const double u = d / r;
    const double smoothstep = u * u * (3.0 - 2.0 * u);
    const double smoothstep_integral = u * u * u * (1.0 - 0.5 * u);  // int_0^u s
    return {g0 + k_limit * d + (k_stop - k_limit) * r * smoothstep_integral,
            k_limit + (k_stop - k_limit) * smoothstep};
}

// Non-linear laws: exponential growth G e^{lambda d}, lambda = ln(factor)/ramp,
// reaching factor*G at the ramp end, plus a cubic Hermite correction that
// vanishes with its slope at the ramp end and makes value and slope match the
// curve at the limit (C1). G is the limit torque, at least the guard
// magnitude. Beyond the ramp: straight on with the end slope factor*lambda*G.
StopSample nonlinear_stop(double g0, double k_limit, const HardStop& stop, double d) {
    const double r = stop.ramp_rad;
    const double lambda = std::log(stop.factor) / r;
    const double g_ref = std::max(g0, stop.min_limit_torque_Nm);
    if (d >= r) {
        const double g_end = stop.factor * g_ref;
        const double slope_end = lambda * g_end;
        return {g_end + slope_end * (d - r), slope_end};
    }
    const double u = d / r;
    const double growth = g_ref * std::exp(lambda * d);
    const double value_gap = g0 - g_ref;                 // correction's value at d = 0
    const double slope_gap = k_limit - lambda * g_ref;   // correction's slope at d = 0
    const double h00 = (1.0 - u) * (1.0 - u) * (1.0 + 2.0 * u);
    const double h10 = u * (1.0 - u) * (1.0 - u);
    const double dh00_du = -6.0 * u * (1.0 - u);
    const double dh10_du = (1.0 - u) * (1.0 - 3.0 * u);
    return {growth + value_gap * h00 + slope_gap * r * h10,
            lambda * growth + value_gap * dh00_du / r + slope_gap * dh10_du};
}

}  // namespace

LawSample evaluate_curve(const LawCurve& curve, double q_rad, std::span<const double> inputs_rad,
                         std::span<const double> spline_second_derivatives) {
    return std::visit(
        [&](const auto& law) -> LawSample {
            using T = std::decay_t<decltype(law)>;
            if constexpr (std::is_same_v<T, LinearLaw>) return evaluate_linear(law, q_rad);
            else if constexpr (std::is_same_v<T, SplineLaw>) return evaluate_spline(law, q_rad, spline_second_derivatives);
            else return evaluate_exponential(law, q_rad, inputs_rad);
        },
        curve);
}

bool is_linear(const PassiveLaw& law) { return std::holds_alternative<LinearLaw>(law.curve); }

LawSample evaluate_law(const PassiveLaw& law, const DofRange& range, double q_rad, std::span<const double> inputs_rad,
                       std::span<const double> spline_second_derivatives) {
    auto curve_with_offset = [&](double q) {
        LawSample s = evaluate_curve(law.curve, q, inputs_rad, spline_second_derivatives);
        s.torque_Nm -= law.offset_Nm;
        return s;
    };
    double sigma = 0.0;  // direction of the restoring torque
    double limit = 0.0;
    if (q_rad > range.upper_rad) {
        sigma = -1.0;
        limit = range.upper_rad;
    } else if (q_rad < range.lower_rad) {
        sigma = 1.0;
        limit = range.lower_rad;
    } else {
        return curve_with_offset(q_rad);
    }
    const LawSample at_limit = curve_with_offset(limit);
    const double d = std::min(std::abs(q_rad - limit), kMaxStopDistanceRad);
    const double g0 = sigma * at_limit.torque_Nm;
    const StopSample s = is_linear(law) ? linear_stop(g0, at_limit.stiffness_Nm_per_rad, law.stop, d)
                                        : nonlinear_stop(g0, at_limit.stiffness_Nm_per_rad, law.stop, d);
    return {sigma * s.g, s.dg_dd};
}

std::string law_problem(const PassiveLaw& law) {
    const HardStop& stop = law.stop;
    if (!(stop.ramp_rad > 0.0) || !std::isfinite(stop.ramp_rad)) return "a hard-stop ramp > 0";
    if (!(stop.factor > 1.0) || !std::isfinite(stop.factor)) return "a hard-stop factor > 1";
    if (!(stop.stop_stiffness_Nm_per_rad >= 0.0) || !std::isfinite(stop.stop_stiffness_Nm_per_rad)) {
        return "a hard-stop stiffness >= 0";
    }
    if (!(stop.min_limit_torque_Nm > 0.0) || !std::isfinite(stop.min_limit_torque_Nm)) {
        return "a hard-stop minimum limit torque > 0";
    }
    if (!std::isfinite(law.offset_Nm)) return "a finite offset";
    if (const auto* linear = std::get_if<LinearLaw>(&law.curve)) {
        if (!(linear->k_negative_Nm_per_rad >= 0.0) || !(linear->k_positive_Nm_per_rad >= 0.0)) {
            return "linear stiffnesses >= 0";
        }
    } else if (const auto* spline = std::get_if<SplineLaw>(&law.curve)) {
        return spline_knots_problem(spline->angles_rad, spline->torques_Nm);
    } else if (const auto* exponential = std::get_if<ExponentialSumLaw>(&law.curve)) {
        const std::size_t n = exponential->inputs.size();
        if (n == 0 || exponential->inputs[0] != "self") return "exponential law inputs starting with \"self\"";
        if (exponential->input_signs.size() != n) return "one input sign per exponential law input";
        for (const ExponentialTerm& term : exponential->terms) {
            if (term.b.size() != n) return "one exponent coefficient per exponential law input in every term";
        }
    }
    return "";
}

}  // namespace fallrecon
