#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "analytic_objectives.hpp"

namespace fallrecon::search {
namespace {

// f = 1 + (a - 0.25)^2 + 0.005 c, b has no effect.
TrialOutcome separable(const TrialPoint& p) {
    const double a = value_of(p, "a");
    const double c = value_of(p, "c");
    return TrialOutcome{1.0 + (a - 0.25) * (a - 0.25) + 0.005 * c, {}, "ok", ""};
}

const MainEffect& effect_of(const Screening& s, const std::string& name) {
    return *std::find_if(s.effects.begin(), s.effects.end(), [&](const MainEffect& e) { return e.name == name; });
}

TEST(Screening, MainEffectsDropNoEffectAndKeepOneThatMatters) {
    const Design design = full_factorial({{"a", "/a", 0.0, 1.0, 3}, {"b", "/b", -5.0, 5.0, 3}, {"c", "/c", 0.0, 2.0, 3}});
    const RunResult run = run_trials(design, separable, RunOptions{});
    const Screening s = main_effects(design, run.records);
    EXPECT_EQ(s.valid_trials, 27);
    // Level means of a: 1 + (a-0.25)^2 + mean(0.005 c) = 1.005 + {0.0625, 0.0625, 0.5625}.
    const double overall = 1.0 + (0.0625 + 0.0625 + 0.5625) / 3.0 + 0.005;
    EXPECT_NEAR(s.overall_mean, overall, 1e-12);
    const MainEffect& a = effect_of(s, "a");
    EXPECT_NEAR(a.levels[0].mean_objective, 1.0675, 1e-12);
    EXPECT_NEAR(a.levels[2].mean_objective, 1.5675, 1e-12);
    EXPECT_EQ(a.levels[1].trials, 9);
    EXPECT_NEAR(a.range, 0.5, 1e-12);
    EXPECT_NEAR(a.relative_range, 0.5 / overall, 1e-12);
    EXPECT_EQ(effect_of(s, "b").range, 0.0);
    EXPECT_NEAR(effect_of(s, "c").relative_range, 0.01 / overall, 1e-12);  // ~0.8 %
    EXPECT_EQ(s.effects.front().name, "a");                                 // ranked by range

    const DropDecision d = drop_small_effects(design, s, 0.02);
    ASSERT_EQ(d.kept.size(), 1u);
    EXPECT_EQ(d.kept[0].name, "a");
    ASSERT_EQ(d.dropped.size(), 2u);
    EXPECT_EQ(d.dropped[0].name, "b");
    EXPECT_EQ(d.dropped[1].name, "c");
    EXPECT_EQ(d.dropped[1].value, 0.0);   // c's best level
    EXPECT_EQ(d.dropped[1].path, "/c");
    // With a threshold below c's 0.8 %, c stays.
    EXPECT_EQ(drop_small_effects(design, s, 0.005).kept.size(), 2u);
}

// f = 10 + a b + 0.01 c + 3 d on a, b in {-1, 0, 1}: a and b have no main
// effect at all (a b averages to 0 over the other's levels), yet each moves
// the objective by |b| or |a| wherever the other is not 0. The paper's rule
// alone would hold both fixed; c is small by both measures; d leads.
TrialOutcome interacting(const TrialPoint& p) {
    return TrialOutcome{10.0 + value_of(p, "a") * value_of(p, "b") + 0.01 * value_of(p, "c") + 3.0 * value_of(p, "d"),
                        {}, "ok", ""};
}

TEST(Screening, ElementaryEffectsKeepAFactorWhoseMainEffectCancels) {
    const Design design = full_factorial(
        {{"a", "/a", -1.0, 1.0, 3}, {"b", "/b", -1.0, 1.0, 3}, {"c", "/c", 0.0, 2.0, 3}, {"d", "/d", 0.0, 1.0, 3}});
    const RunResult run = run_trials(design, interacting, RunOptions{});
    const Screening s = main_effects(design, run.records);
    const MainEffect& a = effect_of(s, "a");
    const MainEffect& b = effect_of(s, "b");
    const MainEffect& c = effect_of(s, "c");
    EXPECT_NEAR(a.range, 0.0, 1e-12);
    EXPECT_NEAR(b.range, 0.0, 1e-12);
    // a's neighbouring levels differ by |b| (b, c, d held): 2 x 27 pairs, mean |b| = 2/3.
    EXPECT_EQ(a.elementary_pairs, 54);
    EXPECT_NEAR(a.elementary_effect, 2.0 / 3.0, 1e-12);
    EXPECT_NEAR(a.relative_elementary_effect, (2.0 / 3.0) / s.overall_mean, 1e-12);
    EXPECT_NEAR(b.elementary_effect, 2.0 / 3.0, 1e-12);
    EXPECT_NEAR(c.elementary_effect, 0.01, 1e-12);
    EXPECT_NEAR(c.range, 0.02, 1e-12);
    EXPECT_EQ(s.effects.front().name, "d");
    const DropDecision decision = drop_small_effects(design, s, 0.02);
    std::vector<std::string> kept, dropped;
    for (const Factor& f : decision.kept) kept.push_back(f.name);
    for (const FixedFactor& f : decision.dropped) dropped.push_back(f.name);
    EXPECT_EQ(kept, (std::vector<std::string>{"a", "b", "d"}));
    EXPECT_EQ(dropped, (std::vector<std::string>{"c"}));
}

TEST(Screening, ElementaryEffectsLeaveOutInvalidNeighbours) {
    // A full factorial whose middle trial went unstable: both its pairs go.
    const Design grid = full_factorial({{"a", "", 0.0, 1.0, 3}});
    std::vector<TrialRecord> records = {{grid.points[0], {1.0, {}, "ok", ""}},
                                        {grid.points[1], {9.0, {}, "unstable", ""}},
                                        {grid.points[2], {2.0, {}, "ok", ""}}};
    const Screening g = main_effects(grid, records);
    EXPECT_EQ(effect_of(g, "a").elementary_pairs, 0);
    EXPECT_TRUE(std::isnan(effect_of(g, "a").relative_elementary_effect));
}

TEST(Screening, InvalidTrialsAreLeftOut) {
    const Design design = full_factorial({{"a", "", 0.0, 1.0, 2}});
    std::vector<TrialRecord> records = {{design.points[0], {5.0, {}, "ok", ""}},
                                        {design.points[1], {1.0, {}, "unstable", ""}}};
    const Screening s = main_effects(design, records);
    EXPECT_EQ(s.valid_trials, 1);
    EXPECT_EQ(s.effects[0].levels[1].trials, 0);
    EXPECT_TRUE(std::isnan(s.effects[0].levels[1].mean_objective));
    EXPECT_EQ(s.effects[0].best_level, 0);
}

TEST(Screening, LhsUsesBins) {
    const Design design = latin_hypercube({{"a", "", 0.0, 1.0, 4}, {"b", "", 0.0, 1.0, 4}}, 40, 3);
    const RunResult run = run_trials(design, [](const TrialPoint& p) {
        return TrialOutcome{1.0 + value_of(p, "a"), {}, "ok", ""};
    }, RunOptions{});
    const Screening s = main_effects(design, run.records);
    const MainEffect& a = effect_of(s, "a");
    ASSERT_EQ(a.levels.size(), 4u);
    for (const LevelEffect& l : a.levels) EXPECT_EQ(l.trials, 10);  // 40 strata, 10 per bin
    EXPECT_EQ(a.best_level, 0);
    EXPECT_EQ(a.best_value, 0.125);                                 // bin centre
    EXPECT_EQ(s.effects.front().name, "a");
    // No pairs one level apart with the rest held: the paper's rule alone.
    EXPECT_TRUE(std::isnan(a.elementary_effect));
    EXPECT_EQ(a.elementary_pairs, 0);
}

TEST(Narrowing, AroundBestTrialClippedToOriginalRange) {
    const std::vector<Factor> original = {{"a", "", 0.0, 1.0, 5}, {"b", "", 0.0, 1.0, 5}};
    const Design design = full_factorial(original);
    // Trial with a = 1.0 (level 4), b = 0.5 (level 2): 1 + 4*5 + 2.
    const TrialPoint& best = design.points[22];
    ASSERT_EQ(value_of(best, "a"), 1.0);
    ASSERT_EQ(value_of(best, "b"), 0.5);
    const std::vector<Factor> narrowed = narrow_around(design, best, 1, original);
    EXPECT_EQ(narrowed[0].min, 0.75);
    EXPECT_EQ(narrowed[0].max, 1.0);
    EXPECT_EQ(narrowed[1].min, 0.25);
    EXPECT_EQ(narrowed[1].max, 0.75);
    const std::vector<Factor> wide = narrow_around(design, best, 3, original);
    EXPECT_EQ(wide[1].min, 0.0);
    EXPECT_EQ(wide[1].max, 1.0);
}

}  // namespace
}  // namespace fallrecon::search
