#include "search/diagnose/profile_interval.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include <tbb/parallel_invoke.h>

#include "search/refine.hpp"

namespace fallrecon::diagnose {
namespace {

constexpr double kInvalidObjective = 1.0e300;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Refits the free values (unknowns, the candidate's other parameters) with
// the profiled parameter held at a value.
class ProfileRefit {
public:
    ProfileRefit(const FitSetup& setup, const DataScorer& scorer, const Candidate& candidate, std::size_t parameter,
                 const ProfileOptions& options)
        : setup_(setup), scorer_(scorer), candidate_(candidate), parameter_(parameter), options_(options) {
        for (std::size_t i = 0; i < setup.unknowns.size(); ++i) {
            const CaseUnknown& u = setup.unknowns[i];
            if (u.max > u.min) {
                factors_.push_back({std::to_string(factors_.size()), u.path, u.min, u.max, 3});
                index_.push_back(static_cast<int>(i));
            }
        }
        for (std::size_t k = 0; k < candidate.parameters.size(); ++k) {
            const CandidateParameter& p = candidate.parameters[k];
            if (k != parameter && p.max > p.min) {
                factors_.push_back({std::to_string(factors_.size()), p.name, p.min, p.max, 3});
                index_.push_back(-1 - static_cast<int>(k));
            }
        }
    }

    // The profile at `value`, warm-started from a neighbouring point.
    ProfilePoint at(double value, const ProfilePoint& from, int& simulations) const {
        ProfilePoint out = from;
        out.value = value;
        out.parameters[parameter_] = value;
        if (factors_.empty()) {
            ++simulations;
            out.chi2_train = objective(out.unknowns, out.parameters);
            if (out.chi2_train >= kInvalidObjective) out.chi2_train = kInfinity;
            return out;
        }
        std::atomic<int> count{0};
        auto apply = [&](const search::TrialPoint& point, std::vector<double>& unknowns, std::vector<double>& parameters) {
            unknowns = out.unknowns;
            parameters = out.parameters;
            for (std::size_t f = 0; f < factors_.size() && f < point.values.size(); ++f) {
                const int i = index_[f];
                if (i >= 0) unknowns[static_cast<std::size_t>(i)] = point.values[f].value;
                else parameters[static_cast<std::size_t>(-1 - i)] = point.values[f].value;
            }
        };
        const search::TrialEvaluator evaluator = [&](const search::TrialPoint& point) {
            std::vector<double> unknowns, parameters;
            apply(point, unknowns, parameters);
            ++count;
            search::TrialOutcome outcome;
            outcome.objective = objective(unknowns, parameters);
            outcome.status = outcome.objective < kInvalidObjective ? search::kStatusOk : "unstable";
            return outcome;
        };
        search::TrialPoint start;
        for (std::size_t f = 0; f < factors_.size(); ++f) {
            const int i = index_[f];
            const double v = i >= 0 ? out.unknowns[static_cast<std::size_t>(i)] : out.parameters[static_cast<std::size_t>(-1 - i)];
            start.values.push_back({factors_[f].name, factors_[f].path, v, -1, false});
        }
        search::RefineOptions refine_options;
        refine_options.algorithm = factors_.size() >= 2 ? "LN_BOBYQA" : "LN_SBPLX";
        refine_options.max_evals = std::max(options_.min_evaluations,
                                            options_.evaluations_per_free_value * static_cast<int>(factors_.size()));
        refine_options.xtol_abs = 1e-3;
        refine_options.ftol_rel = 1e-9;
        refine_options.initial_step = options_.initial_step;
        refine_options.penalty = kInvalidObjective;
        refine_options.threads = 1;
        const search::RefineResult refined = search::refine(factors_, {}, {start}, evaluator, refine_options);
        simulations += count.load();
        out.chi2_train = kInfinity;
        if (!refined.starts.empty() && refined.starts.front().best_objective < kInvalidObjective) {
            apply(refined.starts.front().best_point, out.unknowns, out.parameters);
            out.chi2_train = refined.starts.front().best_objective;
        }
        return out;
    }

private:
    double objective(const std::vector<double>& unknowns, const std::vector<double>& parameters) const {
        const Score s = evaluate_fit(setup_, scorer_, unknowns, &candidate_, parameters, false);
        return s.valid ? s.chi2_train : kInvalidObjective;
    }

    const FitSetup& setup_;
    const DataScorer& scorer_;
    const Candidate& candidate_;
    std::size_t parameter_;
    ProfileOptions options_;
    std::vector<search::Factor> factors_;
    std::vector<int> index_;  // >= 0: unknown index; < 0: -1 - candidate parameter index
};

// Walks from `from` through `values` in order, each refit warm-started from the previous one.
std::vector<ProfilePoint> walk(const ProfileRefit& refit, const ProfilePoint& from, const std::vector<double>& values,
                               int& simulations) {
    std::vector<ProfilePoint> out;
    ProfilePoint previous = from;  // a copy: out's storage moves as it grows
    for (double v : values) {
        out.push_back(refit.at(v, previous, simulations));
        // A failed refit would carry nothing to the next value: keep warm-starting from the last good one.
        if (std::isfinite(out.back().chi2_train)) previous = out.back();
    }
    return out;
}

// Values on one side of `centre`, nearest first, at least `gap` apart and from existing ones.
std::vector<double> side_values(double centre, int direction, const std::vector<double>& offsets, double lo, double hi,
                                double gap, const std::vector<ProfilePoint>& existing) {
    std::vector<double> candidates;
    for (double o : offsets) candidates.push_back(std::clamp(centre + direction * o, lo, hi));
    std::sort(candidates.begin(), candidates.end(), [&](double a, double b) { return direction * a < direction * b; });
    std::vector<double> out;
    for (double v : candidates) {
        if (direction * (v - centre) < gap) continue;
        bool near = !out.empty() && std::abs(v - out.back()) < gap;
        for (const ProfilePoint& p : existing) near = near || std::abs(v - p.value) < gap;
        if (!near) out.push_back(v);
    }
    return out;
}

const ProfilePoint& lowest(const std::vector<ProfilePoint>& points) {
    return *std::min_element(points.begin(), points.end(),
                             [](const ProfilePoint& a, const ProfilePoint& b) { return a.chi2_train < b.chi2_train; });
}

}  // namespace

ProfileInterval profile_interval(const FitSetup& setup, const DataScorer& scorer, const Candidate& candidate,
                                 const FitResult& fit, std::size_t parameter, int parameters_in_model,
                                 const ProfileOptions& options) {
    ProfileInterval out;
    out.parameter = parameter;
    const CandidateParameter& q = candidate.parameters.at(parameter);
    const double lo = q.min, hi = q.max, range = hi - lo;
    const double gap = 0.005 * range;
    out.estimate = fit.parameters.at(parameter);
    const ProfilePoint given{out.estimate, fit.score.valid ? fit.score.chi2_train : kInfinity, fit.unknowns, fit.parameters};
    const ProfileRefit refit(setup, scorer, candidate, parameter, options);
    // The fit's own value refitted too (it can only improve: the refit starts there), so the profile does not
    // depend on how well the given point was fitted in the free values.
    ProfilePoint at_fit = refit.at(out.estimate, given, out.simulations);
    if (!(at_fit.chi2_train < given.chi2_train)) at_fit = given;
    std::vector<ProfilePoint> points{at_fit};

    // Near the estimate in doubling steps, then the whole range on a uniform grid: a rugged profile may have
    // its lowest value far from where the fit stopped.
    std::vector<double> offsets{0.01 * range, 0.02 * range, 0.04 * range, 0.08 * range};
    const int grid = std::max(1, options.grid_intervals);
    for (int i = 0; i <= grid; ++i) offsets.push_back(std::abs(lo + range * i / grid - out.estimate));
    auto both_sides = [&](const ProfilePoint& centre, const std::vector<double>& offs) {
        const std::vector<double> up = side_values(centre.value, +1, offs, lo, hi, gap, points);
        const std::vector<double> down = side_values(centre.value, -1, offs, lo, hi, gap, points);
        std::vector<ProfilePoint> a, b;
        int sa = 0, sb = 0;
        tbb::parallel_invoke([&] { a = walk(refit, centre, up, sa); }, [&] { b = walk(refit, centre, down, sb); });
        out.simulations += sa + sb;
        points.insert(points.end(), a.begin(), a.end());
        points.insert(points.end(), b.begin(), b.end());
    };
    both_sides(at_fit, offsets);
    // Around a lower point met away from the fit, the same doubling steps.
    const ProfilePoint far_best = lowest(points);
    if (std::abs(far_best.value - out.estimate) > gap)
        both_sides(far_best, {0.01 * range, 0.02 * range, 0.04 * range});

    auto by_value = [&] {
        std::sort(points.begin(), points.end(), [](const ProfilePoint& a, const ProfilePoint& b) { return a.value < b.value; });
    };
    by_value();
    out.best = lowest(points);
    const int n = fit.score.n_train;
    out.scale = n > parameters_in_model && std::isfinite(out.best.chi2_train)
                    ? std::max(1.0, out.best.chi2_train / (n - parameters_in_model))
                    : 1.0;
    out.delta_chi2 = 3.841458820694124 * out.scale;  // chi2(1) at 0.95
    auto inside = [&](const ProfilePoint& p) { return p.chi2_train <= out.best.chi2_train + out.delta_chi2; };

    // Bisect each end between the outermost value inside and its outer neighbour.
    auto bisect_end = [&](int direction, int& simulations) {
        std::vector<ProfilePoint> added;
        const std::vector<ProfilePoint>& sorted = points;  // by value; read only while both ends are bisected
        // The outermost value inside on this side: the largest for +1, the smallest for -1.
        int edge = -1;
        for (int i = 0; i < static_cast<int>(sorted.size()); ++i)
            if (inside(sorted[static_cast<std::size_t>(i)]) && (edge < 0 || direction > 0)) edge = i;
        if (edge < 0) return added;
        const int outer = edge + direction;
        if (outer < 0 || outer >= static_cast<int>(sorted.size())) return added;
        ProfilePoint in = sorted[static_cast<std::size_t>(edge)], out_point = sorted[static_cast<std::size_t>(outer)];
        for (int k = 0; k < options.bisections; ++k) {
            ProfilePoint mid = refit.at(0.5 * (in.value + out_point.value), in, simulations);
            added.push_back(mid);
            if (inside(mid)) in = mid;
            else out_point = mid;
        }
        return added;
    };
    std::vector<ProfilePoint> upper_added, lower_added;
    int su = 0, sl = 0;
    tbb::parallel_invoke([&] { upper_added = bisect_end(+1, su); }, [&] { lower_added = bisect_end(-1, sl); });
    out.simulations += su + sl;
    points.insert(points.end(), upper_added.begin(), upper_added.end());
    points.insert(points.end(), lower_added.begin(), lower_added.end());
    by_value();
    out.best = lowest(points);

    bool any = false;
    for (const ProfilePoint& p : points)
        if (inside(p)) {
            out.lower = any ? std::min(out.lower, p.value) : p.value;
            out.upper = any ? std::max(out.upper, p.value) : p.value;
            any = true;
        }
    if (!any) out.lower = out.upper = out.estimate;
    for (const ProfilePoint& p : points)
        if (p.value > out.lower && p.value < out.upper && !inside(p)) out.contiguous = false;
    out.outer_lower = lo;
    out.outer_upper = hi;
    for (const ProfilePoint& p : points) {
        if (inside(p)) continue;
        if (p.value < out.lower) out.outer_lower = std::max(out.outer_lower, p.value);
        if (p.value > out.upper) out.outer_upper = std::min(out.outer_upper, p.value);
    }
    for (std::size_t i = 0; i < points.size(); ++i) {
        const double c = points[i].chi2_train;
        const bool below_left = i == 0 || c < points[i - 1].chi2_train;
        const bool below_right = i + 1 == points.size() || c < points[i + 1].chi2_train;
        if (std::isfinite(c) && below_left && below_right) ++out.local_minima;
    }
    // At a bound when the envelope reaches it (nothing outside was found beyond).
    out.lower_at_bound = any && out.lower <= lo + 1e-12 * std::max(1.0, std::abs(lo));
    out.upper_at_bound = any && out.upper >= hi - 1e-12 * std::max(1.0, std::abs(hi));
    out.improved_fit = std::isfinite(out.best.chi2_train) &&
                       (!std::isfinite(given.chi2_train) ||
                        out.best.chi2_train < given.chi2_train - 1e-9 * std::abs(given.chi2_train));
    out.points = std::move(points);
    return out;
}

}  // namespace fallrecon::diagnose
