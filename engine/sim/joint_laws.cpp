#include "sim/joint_laws.hpp"

#include <algorithm>
#include <span>

#include "body/passive_law_eval.hpp"
#include "body/spline.hpp"
#include "fallrecon/error.hpp"

namespace fallrecon {

JointLaws::JointLaws(const BodyModel& body, const MultibodyLayout& layout, LawSwitches switches)
    : switches_(switches) {
    dofs_.resize(layout.dof_count());
    for (int i = 0; i < layout.dof_count(); ++i) {
        const int j = layout.dof_joint[i];
        const int k = layout.dof_in_joint[i];
        const Dof& dof = body.joints[j].dofs[k];
        DofLaw& out = dofs_[i];
        out.law = &dof.law;
        out.range = dof.range;
        out.damping_Nm_s_per_rad = dof.damping_Nm_s_per_rad;
        out.inputs = {i};
        if (const auto* spline = std::get_if<SplineLaw>(&dof.law.curve))
            out.spline_second_derivatives = natural_spline_second_derivatives(spline->angles_rad, spline->torques_Nm);
        if (const auto* exponential = std::get_if<ExponentialSumLaw>(&dof.law.curve)) {
            for (std::size_t n = 1; n < exponential->inputs.size(); ++n) {
                const int index = find_dof(body, layout, exponential->inputs[n]);
                if (index < 0) {
                    throw InputError("",
                                     "/joints/" + std::to_string(j) + "/dofs/" + std::to_string(k) + "/law/inputs/" +
                                         std::to_string(n),
                                     "\"joint/dof\" naming an existing DOF, got '" + exponential->inputs[n] + "'");
                }
                out.inputs.push_back(index);
            }
        }
    }
}

bool JointLaws::beyond_range(int i, double q) const {
    return q < dofs_[i].range.lower_rad || q > dofs_[i].range.upper_rad;
}

LawSample JointLaws::elastic(int i, const std::vector<double>& q) const {
    const DofLaw& d = dofs_[i];
    double inputs_buffer[8];
    const std::size_t n = std::min<std::size_t>(d.inputs.size(), 8);
    for (std::size_t k = 0; k < n; ++k) inputs_buffer[k] = q[d.inputs[k]];
    const std::span<const double> inputs(inputs_buffer, n);
    const double qi = q[i];
    if (!switches_.passive_laws && !switches_.joint_limits) return {};
    auto curve_only = [&] {
        LawSample s = evaluate_curve(d.law->curve, qi, inputs, d.spline_second_derivatives);
        s.torque_Nm -= d.law->offset_Nm;
        return s;
    };
    if (switches_.passive_laws && switches_.joint_limits) return evaluate_law(*d.law, d.range, qi, inputs, d.spline_second_derivatives);
    if (switches_.passive_laws) return curve_only();
    // Stop only: what the stop adds to the law beyond the range.
    if (!beyond_range(i, qi)) return {};
    const LawSample full = evaluate_law(*d.law, d.range, qi, inputs, d.spline_second_derivatives);
    const LawSample curve = curve_only();
    return {full.torque_Nm - curve.torque_Nm, std::max(0.0, full.stiffness_Nm_per_rad - curve.stiffness_Nm_per_rad)};
}

LawSample JointLaws::curve(int i, const std::vector<double>& q) const {
    if (!switches_.passive_laws) return {};
    const DofLaw& d = dofs_[i];
    double inputs_buffer[8];
    const std::size_t n = std::min<std::size_t>(d.inputs.size(), 8);
    for (std::size_t k = 0; k < n; ++k) inputs_buffer[k] = q[d.inputs[k]];
    LawSample s = evaluate_curve(d.law->curve, q[i], std::span<const double>(inputs_buffer, n), d.spline_second_derivatives);
    s.torque_Nm -= d.law->offset_Nm;
    return s;
}

double JointLaws::energy_from_zero(int i, const std::vector<double>& q) const {
    constexpr int kIntervals = 64;  // even, for Simpson
    std::vector<double> angles = q;
    const double end = q[i];
    if (end == 0.0) return 0.0;
    const double step = end / kIntervals;
    double sum = 0.0;
    for (int n = 0; n <= kIntervals; ++n) {
        angles[i] = n * step;
        const double weight = (n == 0 || n == kIntervals) ? 1.0 : (n % 2 ? 4.0 : 2.0);
        sum += weight * curve(i, angles).torque_Nm;
    }
    return -sum * step / 3.0;
}

double JointLaws::energy_increment(int i, const std::vector<double>& q0, const std::vector<double>& q1, double tau0,
                                   double tau1) const {
    const double a = q0[i];
    const double b = q1[i];
    if (a == b) return 0.0;
    const DofLaw& d = dofs_[i];
    // Kinks strictly between a and b, in the direction of travel.
    double kinks[3];
    int n = 0;
    for (double k : {d.range.lower_rad, 0.0, d.range.upper_rad})
        if ((k - a) * (k - b) < 0.0) kinks[n++] = k;
    if (b < a) std::reverse(kinks, kinks + n);
    // The law's inputs at an intermediate angle s, gathered straight into a
    // small buffer (no copy of the whole angle vector per DOF and step).
    double inputs_buffer[8];
    const std::size_t n_inputs = std::min<std::size_t>(d.inputs.size(), 8);
    auto torque_at = [&](double s) {
        if (!switches_.passive_laws) return 0.0;
        const double f = (s - a) / (b - a);
        for (std::size_t k = 0; k < n_inputs; ++k) {
            const int input = d.inputs[k];
            inputs_buffer[k] = input == i ? s : q0[input] + f * (q1[input] - q0[input]);
        }
        return evaluate_curve(d.law->curve, s, std::span<const double>(inputs_buffer, n_inputs),
                              d.spline_second_derivatives).torque_Nm -
               d.law->offset_Nm;
    };
    double work = 0.0;
    double start = a;
    double tau_start = tau0;
    for (int piece = 0; piece <= n; ++piece) {
        const double end = piece < n ? kinks[piece] : b;
        const double tau_end = piece < n ? torque_at(end) : tau1;
        const double mid = torque_at(0.5 * (start + end));
        work += (end - start) * (tau_start + 4.0 * mid + tau_end) / 6.0;
        start = end;
        tau_start = tau_end;
    }
    return -work;
}

double semi_implicit_torque(const LawSample& elastic, double damping, double qdot, double inverse_inertia,
                            double h, double theta) {
    const double k = std::max(0.0, elastic.stiffness_Nm_per_rad);
    return (elastic.torque_Nm - damping * qdot) / (1.0 + h * inverse_inertia * (damping + theta * h * k));
}

}  // namespace fallrecon
