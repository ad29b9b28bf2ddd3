// Profile intervals of a named cause's parameters, on data with a hidden
// effect (hidden_effect_support.hpp): the interval must hold the hidden
// value and be bracketed by values the data reject; a fit left in the wrong
// place must be moved by the profile to the right one; a parameter profiled
// with others refitted must keep the others consistent.

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "search/diagnose/diagnosis.hpp"
#include "search/diagnose/hidden_effect_support.hpp"
#include "search/diagnose/profile_interval.hpp"

namespace fallrecon::diagnose {
namespace {

using nlohmann::json;

struct Problem {
    json case_json;
    test::HiddenData hidden;
    FitSetup setup;
    CaseTrial trial;
};

Problem knee_spring_problem(double stiffness, std::uint64_t seed) {
    Problem p;
    p.case_json = test::diagnosis_test_case();
    p.hidden = test::hidden_effect_data(
        p.case_json,
        {{"type", "joint_kelvin_voigt"}, {"joint", "right_knee"}, {"dof", "flexion"}, {"stiffness_Nm_per_deg", stiffness}},
        seed);
    p.trial = case_trial(case_from_json(p.case_json, "test"));
    p.setup.case_json = p.case_json;
    p.setup.file = "test";
    p.setup.max_time_s = 1.0 + 0.05;
    return p;
}

FitResult fit_at(const Problem& p, const DataScorer& scorer, const Candidate& c, std::vector<double> parameters) {
    FitResult f;
    f.parameters = std::move(parameters);
    f.score = evaluate_fit(p.setup, scorer, {}, &c, f.parameters, true);
    return f;
}

void print(const char* name, const ProfileInterval& pr) {
    std::printf("MEASURED %s: fit %.4f best %.4f interval [%.4f, %.4f] outer [%.4f, %.4f] minima %d scale %.3f sims %d\n",
                name, pr.estimate, pr.best.value, pr.lower, pr.upper, pr.outer_lower, pr.outer_upper, pr.local_minima,
                pr.scale, pr.simulations);
}

// Through diagnose(): the named spring's profile interval holds the hidden
// 6 N m/deg, its outer bracket holds the envelope, and the values outside
// are rejected by the data (their chi2 exceeds the lowest by more than delta).
TEST(ProfileInterval, HoldsTheHiddenSpringAndRejectsTheValuesOutside) {
    const Problem p = knee_spring_problem(6.0, 14);
    DiagnoseOptions o;
    o.candidates.only = {"joint_kelvin_voigt:right_knee/flexion", "joint_kelvin_voigt:left_knee/flexion"};
    o.inverse_dynamics = false;
    o.max_effects = 1;
    o.threads = 1;
    o.fit.screen_levels = 5;
    o.fit.evaluations_per_parameter = 8;
    o.fit.min_evaluations = 10;
    const Diagnosis d = diagnose(p.case_json, "test", p.hidden.data, o);
    ASSERT_EQ(d.rounds.size(), 1u);
    const DiagnosisRound& r = d.rounds.front();
    ASSERT_TRUE(r.named.has_value()) << d.verdict;
    ASSERT_EQ(r.profiles.size(), 1u);
    const ProfileInterval& pr = r.profiles.front();
    print("knee_6 profile", pr);
    ASSERT_EQ(r.parameters.size(), 1u);
    std::printf("MEASURED knee_6 Wald sigma %.5f\n", r.parameters.front().sigma);
    EXPECT_LE(pr.outer_lower, pr.lower);
    EXPECT_LE(pr.lower, pr.upper);
    EXPECT_LE(pr.upper, pr.outer_upper);
    EXPECT_LE(pr.outer_lower, 6.0);
    EXPECT_GE(pr.outer_upper, 6.0);
    // Informative: the data pin the spring (measured: a bracket of 0.075 N m/deg).
    EXPECT_LT(pr.outer_upper - pr.outer_lower, 1.0);
    EXPECT_FALSE(pr.lower_at_bound);
    EXPECT_FALSE(pr.upper_at_bound);
    // The scan covers the range, and every value outside the bracket is rejected.
    EXPECT_GE(pr.points.size(), 13u);
    for (const ProfilePoint& x : pr.points)
        if (x.value < pr.outer_lower || x.value > pr.outer_upper)
            EXPECT_GT(x.chi2_train, pr.best.chi2_train + pr.delta_chi2) << x.value;
    // The JSON carries it as ci95, with the Wald interval for comparison.
    const json j = diagnosis_to_json(d);
    const json& q = j.at("named_cause").at("parameters").at(0);
    EXPECT_DOUBLE_EQ(q.at("ci95").at(0).get<double>(), pr.outer_lower);
    EXPECT_DOUBLE_EQ(q.at("ci95").at(1).get<double>(), pr.outer_upper);
    EXPECT_TRUE(q.at("wald_ci95").is_array());
    EXPECT_EQ(q.at("profile").at("points").size(), pr.points.size());
}

// A fit left at a wrong value (12 N m/deg against the hidden 3) is moved:
// the profile meets a lower chi2 near the truth and says so.
TEST(ProfileInterval, MovesAFitLeftInAWrongPlace) {
    const Problem p = knee_spring_problem(3.0, 31);
    const DataScorer scorer(p.trial.body, p.hidden.data, SplitOptions{});
    const Candidate c =
        make_candidate("joint_kelvin_voigt", "right_knee/flexion", p.trial.body, p.trial.scene, 1.0);
    const FitResult wrong = fit_at(p, scorer, c, {12.0});
    const ProfileInterval pr = profile_interval(p.setup, scorer, c, wrong, 0, 1);
    print("knee_3 from 12", pr);
    EXPECT_TRUE(pr.improved_fit);
    EXPECT_LT(pr.best.chi2_train, wrong.score.chi2_train);
    EXPECT_NEAR(pr.best.value, 3.0, 0.3);
    EXPECT_LE(pr.outer_lower, 3.0);
    EXPECT_GE(pr.outer_upper, 3.0);
    EXPECT_GT(pr.lower, 1.0);  // the wrong value and "no spring" are outside
    EXPECT_LT(pr.upper, 12.0);
}

// A push's time profiled with its impulse refitted at every value: the
// interval lies within a step of the hidden time, and the refitted impulse
// at the best value is near the hidden one.
TEST(ProfileInterval, RefitsTheOtherParametersAlongTheProfile) {
    Problem p;
    p.case_json = test::diagnosis_test_case();
    p.hidden = test::hidden_effect_data(p.case_json,
                                        {{"type", "push"}, {"segment", "central_torso"}, {"direction", {0, 1, 0}},
                                         {"impulse_Ns", 20.0}, {"time_s", 0.3}},
                                        41);
    p.trial = case_trial(case_from_json(p.case_json, "test"));
    p.setup.case_json = p.case_json;
    p.setup.file = "test";
    p.setup.max_time_s = 1.05;
    const DataScorer scorer(p.trial.body, p.hidden.data, SplitOptions{});
    const Candidate c = make_candidate("push", "central_torso", p.trial.body, p.trial.scene, 1.0, {}, 0.3);
    std::size_t jx = 0, jy = 0, jt = 0;
    for (std::size_t i = 0; i < c.parameters.size(); ++i) {
        if (c.parameters[i].name == "impulse_x_Ns") jx = i;
        if (c.parameters[i].name == "impulse_y_Ns") jy = i;
        if (c.parameters[i].name == "time_s") jt = i;
    }
    // Start from the right time but a wrong impulse: the profile of the time must refit the impulse.
    std::vector<double> start(c.parameters.size(), 0.0);
    start[jt] = 0.3;
    start[jy] = 12.0;
    const FitResult f = fit_at(p, scorer, c, start);
    ProfileOptions po;
    po.grid_intervals = 4;
    po.evaluations_per_free_value = 3;
    po.min_evaluations = 6;
    const ProfileInterval pr = profile_interval(p.setup, scorer, c, f, jt, 3, po);
    print("push time", pr);
    std::printf("MEASURED push time: best impulse x %.3f y %.3f\n", pr.best.parameters[jx], pr.best.parameters[jy]);
    EXPECT_TRUE(pr.improved_fit);
    EXPECT_NEAR(pr.best.parameters[jy], 20.0, 2.0);
    EXPECT_NEAR(pr.best.parameters[jx], 0.0, 2.0);
    // The hidden push acted at the first step at or after 0.3 s, the
    // candidate splits its impulse between two steps: the time is resolved to
    // the step, not better (measured: best 0.3006 s, bracket 0.3003-0.3012 s).
    const double step = p.trial.settings.step_s;
    EXPECT_NEAR(pr.best.value, 0.3, step);
    EXPECT_LE(pr.outer_lower, 0.3 + step);
    EXPECT_GE(pr.outer_upper, 0.3 - step);
    EXPECT_LT(pr.outer_upper - pr.outer_lower, step);
}

}  // namespace
}  // namespace fallrecon::diagnose
