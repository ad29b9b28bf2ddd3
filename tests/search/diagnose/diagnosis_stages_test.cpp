// The diagnosis's economies and controls (diagnosis.cpp):
//  - staged refits: with more candidates than refit_top, every candidate is
//    screened and only the best by training chi2 are refitted; the named
//    cause must be the one the full refit names, with the same fit;
//  - promotion: a screened-only candidate tied with the best is refitted,
//    so that an ambiguity is still reported;
//  - the control refit: a candidate that does nothing must not be named
//    for having refitted the case's unknowns better than the baseline did.

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "search/diagnose/diagnosis.hpp"
#include "search/diagnose/hidden_effect_support.hpp"

namespace fallrecon::diagnose {
namespace {

using nlohmann::json;

DiagnoseOptions options_for(const std::vector<std::string>& candidates, int refit_top) {
    DiagnoseOptions o;
    o.candidates.only = candidates;
    o.inverse_dynamics = false;
    o.max_effects = 1;
    o.threads = 2;
    o.profile = false;
    o.fit.screen_levels = 5;
    o.fit.screen_points_per_parameter = 4;
    o.fit.evaluations_per_parameter = 8;
    o.fit.min_evaluations = 10;
    o.refit_top = refit_top;
    return o;
}

int refitted(const DiagnosisRound& r) {
    return static_cast<int>(std::count_if(r.ranked.begin(), r.ranked.end(), [](const CandidateResult& c) { return !c.fit.screened; }));
}

const CandidateResult& by_id(const DiagnosisRound& r, const std::string& id) {
    for (const CandidateResult& c : r.ranked)
        if (c.candidate.id == id) return c;
    throw std::runtime_error("no candidate " + id);
}

TEST(StagedRefits, NameWhatRefittingEveryCandidateNamesWithTheSameFit) {
    const json case_json = test::diagnosis_test_case();
    const json effect = {{"type", "joint_kelvin_voigt"}, {"joint", "right_knee"}, {"dof", "flexion"}, {"stiffness_Nm_per_deg", 6.0}};
    const test::HiddenData hidden = test::hidden_effect_data(case_json, effect, 14);
    const std::vector<std::string> candidates = {"contact_compliance:floor", "joint_kelvin_voigt:left_knee/flexion",
                                                 "surface_friction:floor", "joint_kelvin_voigt:right_knee/flexion"};
    const Diagnosis all = diagnose(case_json, "test", hidden.data, options_for(candidates, 0));
    const Diagnosis staged = diagnose(case_json, "test", hidden.data, options_for(candidates, 1));
    ASSERT_NE(named_cause(all), nullptr) << all.verdict;
    ASSERT_NE(named_cause(staged), nullptr) << staged.verdict;
    EXPECT_EQ(named_cause(staged)->candidate.id, "joint_kelvin_voigt:right_knee/flexion");
    EXPECT_EQ(named_cause(staged)->candidate.id, named_cause(all)->candidate.id);
    // The named one is refitted from the same screen in both: the same values.
    EXPECT_EQ(named_cause(staged)->fit.parameters, named_cause(all)->fit.parameters);
    EXPECT_EQ(named_cause(staged)->fit.score.chi2_held, named_cause(all)->fit.score.chi2_held);
    // Bonferroni over every candidate, refitted or not.
    EXPECT_EQ(staged.rounds[0].threshold_p, all.rounds[0].threshold_p);
    EXPECT_EQ(refitted(all.rounds[0]), 4);
    EXPECT_EQ(staged.rounds[0].refit_top, 1);
    EXPECT_EQ(refitted(staged.rounds[0]), 1);
    EXPECT_LT(staged.simulations, all.simulations);
    // A screened-only candidate reports its screen's best point, scored on the held-out part.
    const CandidateResult& pruned = by_id(staged.rounds[0], "surface_friction:floor");
    EXPECT_TRUE(pruned.fit.screened);
    EXPECT_TRUE(pruned.fit.score.valid);
    EXPECT_GT(pruned.fit.score.n_held, 0);
    EXPECT_GE(pruned.fit.simulations, 1 + 5 + 1);  // its start, the 5 screen levels and the polish (at most 5)
    EXPECT_LE(pruned.fit.simulations, 1 + 5 + 5);
    // Its screened chi2 bounds its refitted one from above (training part).
    EXPECT_GE(pruned.fit.score.chi2_train, by_id(all.rounds[0], "surface_friction:floor").fit.score.chi2_train);
    std::printf("MEASURED staged: %d simulations against %d refitting all 4\n", staged.simulations, all.simulations);
    const json j = diagnosis_to_json(staged);
    EXPECT_EQ(j.at("rounds")[0].at("candidates_refitted").get<int>(), 1);
    EXPECT_EQ(j.at("rounds")[0].at("candidates")[0].at("fit_stage"), "refitted");
}

// The mirror-symmetric pair of confounded_pair (diagnosis_test.cpp) with
// only one refitted after the screen: the other, tied with it, is promoted
// and refitted, and the ambiguity is reported.
TEST(StagedRefits, PromoteAScreenedCandidateTiedWithTheBest) {
    const json case_json = test::diagnosis_test_case();
    const Diagnosis d = diagnose(case_json, "test", test::confounded_arm_data(case_json),
                                 options_for({"segment_inertia:left_upper_arm", "segment_inertia:right_upper_arm"}, 1));
    EXPECT_TRUE(d.ambiguous) << d.verdict;
    EXPECT_EQ(named_cause(d), nullptr);
    ASSERT_EQ(d.rounds.size(), 1u);
    EXPECT_EQ(refitted(d.rounds[0]), 2);
    EXPECT_EQ(d.rounds[0].indistinguishable.size(), 1u);
}

// A candidate that cannot change the fall (the friction of a wall the body
// never reaches) refits the push speed, one of the case's unknowns, further
// than a deliberately short baseline fit did. Without the control refit it
// is named; with it, the baseline refitted from its push speed is the base
// and nothing is named.
TEST(ControlRefit, KeepsANoOpCandidateFromBeingNamedForABetterFitOfTheUnknowns) {
    json case_json = test::diagnosis_test_case();
    const test::HiddenData hidden = test::hidden_effect_data(case_json, nullptr, 41);  // push speed 1.5, nothing hidden
    case_json["scene"]["surfaces"].push_back(
        {{"name", "far_wall"}, {"type", "box"}, {"center_m", {40.0, 0.0, 1.0}}, {"size_m", {0.2, 4.0, 2.0}}});
    case_json["initial"]["push"]["speed"] = 0.9;
    case_json["unknowns"] = json::array({{{"name", "push_speed"}, {"path", "initial.push.speed"}, {"min", 0.5}, {"max", 3.0}}});
    DiagnoseOptions o = options_for({"surface_friction:far_wall"}, 0);
    o.fit.evaluations_per_parameter = 6;  // the baseline: 6 evaluations in one unknown; the candidate 12 in two
    o.fit.min_evaluations = 4;
    o.fit.initial_step = 0.01;            // small first steps: the short baseline fit stops short of 1.5
    o.control_refit = false;
    const Diagnosis without = diagnose(case_json, "test", hidden.data, o);
    o.control_refit = true;
    const Diagnosis with = diagnose(case_json, "test", hidden.data, o);
    ASSERT_EQ(without.rounds.size(), 1u);
    ASSERT_EQ(with.rounds.size(), 1u);
    const CandidateResult& no_op = without.rounds[0].ranked.front();
    std::printf("MEASURED no-op candidate: baseline push speed %.4f chi2 train %.1f; candidate %.4f chi2 train %.1f, "
                "held-out gain %.1f p %.3g\n",
                without.baseline.unknowns[0], without.baseline.score.chi2_train, no_op.fit.unknowns[0],
                no_op.fit.score.chi2_train, no_op.held_out_gain, no_op.test.p_value);
    ASSERT_NE(named_cause(without), nullptr) << "the set-up no longer shows the defect: " << without.verdict;
    EXPECT_EQ(named_cause(with), nullptr) << with.verdict;
    ASSERT_EQ(with.rounds[0].controls.size(), 1u);
    const DiagnosisRound::Control& c = with.rounds[0].controls[0];
    EXPECT_EQ(c.from, "surface_friction:far_wall");
    EXPECT_TRUE(c.adopted);
    EXPECT_LT(c.chi2_train, c.chi2_train_before);
    EXPECT_EQ(with.rounds[0].base_fit.score.chi2_train, c.chi2_train);
    // Nothing named: the final fit, and the extended case's push speed, are the control's.
    EXPECT_EQ(with.final_fit.score.chi2_train, c.chi2_train);
    EXPECT_EQ(with.extended_case.at("initial").at("push").at("speed").get<double>(), with.final_fit.unknowns.at(0));
    EXPECT_NEAR(with.final_fit.unknowns.at(0), 1.5, 0.05);
    std::printf("MEASURED control: base chi2 train %.1f -> %.1f, the no-op's held-out gain %.1f (p %.3g)\n",
                c.chi2_train_before, c.chi2_train, with.rounds[0].ranked.front().held_out_gain,
                with.rounds[0].ranked.front().test.p_value);
}

}  // namespace
}  // namespace fallrecon::diagnose
