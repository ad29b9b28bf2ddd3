// Scoring and fitting a case against measured data (fit.cpp): the held-out
// residuals' autocorrelation tells noise from a smooth misfit; the screen
// holds the unknowns, polishes the effect's parameters and keeps the
// held-out samples; the refit continues it.

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "search/diagnose/fit.hpp"
#include "search/diagnose/hidden_effect_support.hpp"

namespace fallrecon::diagnose {
namespace {

using nlohmann::json;

struct Problem {
    json case_json = test::diagnosis_test_case();
    FitSetup fit;
    Problem() {
        fit.case_json = case_json;
        fit.file = "test";
        fit.max_time_s = 1.05;
    }
};

// The model that made the data leaves white noise (rho about 0); the model
// without the hidden spring leaves a smooth misfit (rho near 1).
TEST(DataScorer, HeldOutAutocorrelationTellsNoiseFromAMisfit) {
    const Problem s;
    const json spring = {{"type", "joint_kelvin_voigt"}, {"joint", "right_knee"}, {"dof", "flexion"}, {"stiffness_Nm_per_deg", 6.0}};
    const test::HiddenData hidden = test::hidden_effect_data(s.case_json, spring, 51);
    const Candidate knee = make_candidate("joint_kelvin_voigt", "right_knee/flexion",
                                          case_trial(case_from_json(s.case_json, "test")).body,
                                          case_trial(case_from_json(s.case_json, "test")).scene, 1.0);
    const DataScorer scorer(case_trial(case_from_json(s.case_json, "test")).body, hidden.data, SplitOptions{});
    std::vector<double> truth;
    for (const CandidateParameter& p : knee.parameters) truth.push_back(p.name == "stiffness_Nm_per_deg" ? 6.0 : p.start);
    const Score right = evaluate_fit(s.fit, scorer, {}, &knee, truth, false);
    const Score wrong = evaluate_fit(s.fit, scorer, {}, nullptr, {}, false);
    std::printf("MEASURED held-out rho: truth %.4f (chi2/n %.3f), without the spring %.4f (chi2/n %.1f)\n",
                right.held_autocorrelation(), right.chi2_held / right.n_held, wrong.held_autocorrelation(),
                wrong.chi2_held / wrong.n_held);
    EXPECT_LT(right.held_autocorrelation(), 0.1);
    EXPECT_GT(wrong.held_autocorrelation(), 0.8);
}

TEST(Fit, TheScreenHoldsTheUnknownsAndTheRefitContinuesIt) {
    Problem s;
    s.case_json["unknowns"] = json::array({{{"name", "push_speed"}, {"path", "initial.push.speed"}, {"min", 1.0}, {"max", 2.0}}});
    s.fit.case_json = s.case_json;
    s.fit.unknowns = read_case_unknowns(s.case_json, "test");
    const json spring = {{"type", "joint_kelvin_voigt"}, {"joint", "right_knee"}, {"dof", "flexion"}, {"stiffness_Nm_per_deg", 4.0}};
    const CaseTrial trial = case_trial(case_from_json(s.case_json, "test"));
    const test::HiddenData hidden = test::hidden_effect_data(s.case_json, spring, 52);
    const DataScorer scorer(trial.body, hidden.data, SplitOptions{});
    const Candidate knee = make_candidate("joint_kelvin_voigt", "right_knee/flexion", trial.body, trial.scene, 1.0);
    FitOptions o;
    o.screen_levels = 5;
    const std::vector<double> start = {1.2};
    const FitResult screened = screen_fit(s.fit, scorer, &knee, start, o);
    EXPECT_TRUE(screened.screened);
    EXPECT_EQ(screened.unknowns, start);
    EXPECT_GE(screened.simulations, 1 + 5 + 1);  // the start, 5 levels, then the polish (at most 5)
    EXPECT_LE(screened.simulations, 1 + 5 + 5);
    EXPECT_GT(screened.score.n_held, 0);
    EXPECT_EQ(screened.score.r2_held.size(), static_cast<std::size_t>(screened.score.n_held));
    const FitResult refined = refine_fit(s.fit, scorer, &knee, screened, o);
    EXPECT_FALSE(refined.screened);
    EXPECT_GT(refined.simulations, screened.simulations);
    EXPECT_LE(refined.score.chi2_train, screened.score.chi2_train);
    EXPECT_NEAR(refined.unknowns[0], 1.5, 0.05);  // the case's own push speed made the data
    // fit() is the two stages.
    const FitResult whole = fit(s.fit, scorer, &knee, start, o);
    EXPECT_EQ(whole.parameters, refined.parameters);
    EXPECT_EQ(whole.simulations, refined.simulations);
    // Nothing to screen: the start, unscored.
    const FitResult none = screen_fit(s.fit, scorer, nullptr, start, o);
    EXPECT_FALSE(none.screened);
    EXPECT_EQ(none.simulations, 0);
}

}  // namespace
}  // namespace fallrecon::diagnose
