#include "screening.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "fallrecon/error.hpp"

namespace fallrecon::search {

namespace {

std::vector<double> level_values(const Design& design, const Factor& f) {
    if (design.kind == DesignKind::full_factorial) return factor_levels(f);
    std::vector<double> centres;
    for (int b = 0; b < f.levels; ++b) centres.push_back(f.min + (b + 0.5) * (f.max - f.min) / f.levels);
    return centres;
}

double grid_step(const Design& design, const Factor& f) {
    if (design.kind == DesignKind::full_factorial) return f.levels > 1 ? (f.max - f.min) / (f.levels - 1) : 0.0;
    return (f.max - f.min) / f.levels;
}

// Each factor's elementary effects in a full factorial (screening.hpp): the
// valid trials indexed by their levels (mixed radix, factor 0 fastest), then
// every pair one level apart in factor j.
void add_elementary_effects(const Design& design, const std::vector<TrialRecord>& records, Screening& screening) {
    if (design.kind != DesignKind::full_factorial) return;
    const std::size_t n = design.factors.size();
    std::vector<std::size_t> stride(n, 1);
    std::size_t cells = 1;
    for (std::size_t j = 0; j < n; ++j) {
        stride[j] = cells;
        cells *= static_cast<std::size_t>(std::max(1, design.factors[j].levels));
    }
    std::vector<double> objective(cells, std::numeric_limits<double>::quiet_NaN());
    for (const TrialRecord& r : records) {
        if (!is_valid(r.outcome) || r.point.values.size() < n) continue;
        std::size_t index = 0;
        bool on_grid = true;
        for (std::size_t j = 0; j < n; ++j) {
            const int level = r.point.values[j].level;
            on_grid = on_grid && level >= 0 && level < design.factors[j].levels;
            if (on_grid) index += static_cast<std::size_t>(level) * stride[j];
        }
        if (on_grid) objective[index] = r.outcome.objective;
    }
    for (std::size_t j = 0; j < n; ++j) {
        const int levels = design.factors[j].levels;
        double sum = 0.0;
        int pairs = 0;
        for (std::size_t i = 0; i < cells; ++i) {
            const int level = static_cast<int>((i / stride[j]) % static_cast<std::size_t>(std::max(1, levels)));
            if (level + 1 >= levels) continue;
            const double a = objective[i], b = objective[i + stride[j]];
            if (std::isnan(a) || std::isnan(b)) continue;
            sum += std::abs(b - a);
            ++pairs;
        }
        auto effect = std::find_if(screening.effects.begin(), screening.effects.end(),
                                   [&](const MainEffect& e) { return e.name == design.factors[j].name; });
        if (effect == screening.effects.end() || pairs == 0) continue;
        effect->elementary_pairs = pairs;
        effect->elementary_effect = sum / pairs;
        const double mean = std::abs(screening.overall_mean);
        effect->relative_elementary_effect =
            mean > 0.0 ? effect->elementary_effect / mean
                       : (effect->elementary_effect == 0.0 ? 0.0 : std::numeric_limits<double>::infinity());
    }
}

}  // namespace

Screening main_effects(const Design& design, const std::vector<TrialRecord>& records) {
    Screening screening;
    double sum = 0.0;
    for (const TrialRecord& r : records)
        if (is_valid(r.outcome)) {
            sum += r.outcome.objective;
            ++screening.valid_trials;
        }
    screening.overall_mean = screening.valid_trials > 0 ? sum / screening.valid_trials
                                                        : std::numeric_limits<double>::quiet_NaN();

    for (std::size_t j = 0; j < design.factors.size(); ++j) {
        const Factor& f = design.factors[j];
        const std::vector<double> values = level_values(design, f);
        std::vector<double> sums(values.size(), 0.0);
        std::vector<int> counts(values.size(), 0);
        for (const TrialRecord& r : records) {
            if (!is_valid(r.outcome) || j >= r.point.values.size()) continue;
            const int level = r.point.values[j].level;
            if (level < 0 || level >= static_cast<int>(values.size())) continue;
            sums[level] += r.outcome.objective;
            ++counts[level];
        }
        MainEffect effect;
        effect.name = f.name;
        double lowest = std::numeric_limits<double>::infinity();
        double highest = -std::numeric_limits<double>::infinity();
        for (std::size_t l = 0; l < values.size(); ++l) {
            const double mean = counts[l] > 0 ? sums[l] / counts[l] : std::numeric_limits<double>::quiet_NaN();
            effect.levels.push_back(LevelEffect{static_cast<int>(l), values[l], mean, counts[l]});
            if (counts[l] == 0) continue;
            if (mean < lowest) {
                lowest = mean;
                effect.best_level = static_cast<int>(l);
                effect.best_value = values[l];
            }
            highest = std::max(highest, mean);
        }
        if (effect.best_level < 0) {
            effect.range = std::numeric_limits<double>::quiet_NaN();
            effect.relative_range = std::numeric_limits<double>::quiet_NaN();
        } else {
            effect.range = highest - lowest;
            const double mean = std::abs(screening.overall_mean);
            effect.relative_range = mean > 0.0 ? effect.range / mean
                                               : (effect.range == 0.0 ? 0.0 : std::numeric_limits<double>::infinity());
        }
        screening.effects.push_back(std::move(effect));
    }
    add_elementary_effects(design, records, screening);
    // Largest range first; NaN (no data) last; stable keeps design order on ties.
    std::stable_sort(screening.effects.begin(), screening.effects.end(), [](const MainEffect& a, const MainEffect& b) {
        const double ra = std::isnan(a.range) ? -1.0 : a.range;
        const double rb = std::isnan(b.range) ? -1.0 : b.range;
        return ra > rb;
    });
    return screening;
}

DropDecision drop_small_effects(const Design& design, const Screening& screening, double threshold) {
    DropDecision decision;
    const std::string top = screening.effects.empty() ? std::string() : screening.effects.front().name;
    for (const Factor& f : design.factors) {
        const auto effect = std::find_if(screening.effects.begin(), screening.effects.end(),
                                         [&](const MainEffect& e) { return e.name == f.name; });
        const bool measurable = effect != screening.effects.end() && !std::isnan(effect->relative_range);
        // NaN (no pairs, or not a full factorial): the paper's rule alone.
        const bool elementary_small = measurable && !(effect->relative_elementary_effect >= threshold);
        if (measurable && f.name != top && effect->relative_range < threshold && elementary_small)
            decision.dropped.push_back(FixedFactor{f.name, f.path, effect->best_value});
        else
            decision.kept.push_back(f);
    }
    return decision;
}

std::vector<Factor> narrow_around(const Design& design, const TrialPoint& best, int steps,
                                  const std::vector<Factor>& original) {
    if (steps < 0) throw InputError("", "/narrow/steps", "a non-negative number of grid steps");
    std::vector<Factor> narrowed;
    for (const Factor& f : design.factors) {
        const auto bound = std::find_if(original.begin(), original.end(), [&](const Factor& o) { return o.name == f.name; });
        const double lo = bound != original.end() ? bound->min : f.min;
        const double hi = bound != original.end() ? bound->max : f.max;
        const double centre = value_of(best, f.name);
        const double half = steps * grid_step(design, f);
        Factor n = f;
        n.min = std::max(lo, centre - half);
        n.max = std::min(hi, centre + half);
        narrowed.push_back(n);
    }
    return narrowed;
}

}  // namespace fallrecon::search
