#include "search/reconstruct/numerical_check.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

namespace fallrecon::reconstruct {

std::vector<NumericalVariant> resolution_variants(double step_s, int iterations) {
    return {{"half step", "simulation.step_s", 0.5 * step_s},
            {"twice the solver iterations", "simulation.solver_iterations", 2.0 * iterations}};
}

NumericalVariant nudge_variant(const std::vector<Unknown>& unknowns, double fraction) {
    NumericalVariant v{"nudged unknowns", "unknowns", fraction, {}};
    for (const Unknown& u : unknowns)
        if (u.max > u.min) v.nudges.push_back({u.path, fraction * (u.max - u.min), u.min, u.max});
    return v;
}

search::TrialPoint with_variant(const search::TrialPoint& point, const NumericalVariant& variant) {
    search::TrialPoint out = point;
    if (variant.nudges.empty()) {
        out.values.push_back(search::FactorValue{variant.path, variant.path, variant.value, -1, true});
        return out;
    }
    for (search::FactorValue& value : out.values)
        for (const UnknownNudge& n : variant.nudges)
            if (value.path == n.path)
                value.value = value.value + n.offset <= n.max ? value.value + n.offset : value.value - n.offset;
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
