#include "search/reconstruct/numerical_check.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <string>

namespace fallrecon::reconstruct {

std::vector<NumericalVariant> resolution_variants(double step_s, int iterations, double contact_resolution) {
    std::vector<NumericalVariant> out = {{"half step", "simulation.step_s", 0.5 * step_s, {}, {}},
                                         {"twice the solver iterations", "simulation.solver_iterations", 2.0 * iterations, {}, {}}};
    if (contact_resolution > 0.0) out[0].also.emplace_back("simulation.contact_resolution", 0.5 * contact_resolution);
    if (contact_resolution > 0.0 && contact_resolution <= kResolvedContacts)
        out.push_back({"contacts twice as finely resolved", "simulation.contact_resolution", 0.5 * contact_resolution, {}, {}});
    else
        out.push_back({"resolved contacts", "simulation.contact_resolution", kResolvedContacts, {}, {}});
    return out;
}

NumericalVariant contact_points_variant(bool single_point_contacts) {
    if (single_point_contacts) return {"the manifold's contact points", "simulation.single_point_contacts", 0.0, {}, {}};
    return {"one contact point per pair", "simulation.single_point_contacts", 1.0, {}, {}};
}

NumericalVariant stop_model_variant(bool stop_rows, bool rigid_stops) {
    if (rigid_stops && stop_rows) return {"the stop law as solver rows", "simulation.rigid_stops", 0.0, {}, {}};
    if (rigid_stops) return {"the stop law by the per-DOF formula", "simulation.rigid_stops", 0.0, {}, {}};
    return {"the hard stops as rigid limits", "simulation.rigid_stops", 1.0, {}, {}};
}

NumericalVariant integrator_variant(Integrator integrator) {
    if (integrator == Integrator::midpoint)
        return {"semi-implicit Euler steps", "simulation.integrator", static_cast<double>(Integrator::semi_implicit_euler), {}, {}};
    return {"midpoint steps", "simulation.integrator", static_cast<double>(Integrator::midpoint), {}, {}};
}

NumericalVariant nudge_variant(const std::vector<Unknown>& unknowns, double fraction) {
    NumericalVariant v{"nudged unknowns", "unknowns", fraction, {}, {}};
    for (const Unknown& u : unknowns)
        if (u.max > u.min) v.nudges.push_back({u.path, fraction * (u.max - u.min), u.min, u.max});
    return v;
}

double nudge_sign(int k, std::size_t j) {
    const unsigned u = static_cast<unsigned>(k), bit = static_cast<unsigned>(j);
    const unsigned negative = (u & 1u) ^ ((u >> 1) & bit & 1u) ^ ((u >> 2) & (bit >> 1) & 1u) ^ ((u >> 3) & (bit >> 2) & 1u);
    return negative ? -1.0 : 1.0;
}

std::vector<NumericalVariant> nudge_variants(const std::vector<Unknown>& unknowns, int count, double fraction) {
    std::vector<NumericalVariant> out;
    for (int k = 0; k < count; ++k) {
        NumericalVariant v = nudge_variant(unknowns, fraction);
        v.name += " " + std::to_string(k + 1);
        for (std::size_t j = 0; j < v.nudges.size(); ++j) v.nudges[j].offset *= nudge_sign(k, j);
        out.push_back(std::move(v));
    }
    return out;
}

search::TrialPoint with_variant(const search::TrialPoint& point, const NumericalVariant& variant) {
    search::TrialPoint out = point;
    if (variant.nudges.empty()) {
        out.values.push_back(search::FactorValue{variant.path, variant.path, variant.value, -1, true});
        for (const auto& [path, value] : variant.also) out.values.push_back(search::FactorValue{path, path, value, -1, true});
        return out;
    }
    for (search::FactorValue& value : out.values)
        for (const UnknownNudge& n : variant.nudges)
            if (value.path == n.path)
                value.value = value.value + n.offset <= n.max && value.value + n.offset >= n.min
                                  ? value.value + n.offset
                                  : value.value - n.offset;
    return out;
}

std::vector<NumericalCheck> check_numerics(const search::TrialPoint& point, double objective,
                                           const std::vector<NumericalVariant>& variants,
                                           const search::TrialEvaluator& evaluator) {
    std::vector<NumericalCheck> checks;
    for (const NumericalVariant& v : variants) {
        NumericalCheck c;
        c.variant = v;
        try {
            c.outcome = evaluator(with_variant(point, v));
        } catch (const search::AbortRun&) {
            throw;
        } catch (const std::exception& e) {
            c.outcome = search::TrialOutcome{search::kDefaultPenalty, {}, search::kStatusFailed, e.what()};
        }
        if (search::is_valid(c.outcome)) c.change = c.outcome.objective - objective;
        checks.push_back(std::move(c));
    }
    return checks;
}

double largest_change(const std::vector<NumericalCheck>& checks) {
    double largest = 0.0;
    for (const NumericalCheck& c : checks) {
        if (!search::is_valid(c.outcome)) return std::numeric_limits<double>::infinity();
        largest = std::max(largest, std::abs(c.change));
    }
    return largest;
}

}  // namespace fallrecon::reconstruct
