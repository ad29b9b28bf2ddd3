// The diagnosis on data with a hidden effect (hidden_effect_support.hpp):
// five effect types at two magnitudes each must be named at the right
// place with the parameter recovered and a positive held-out gain; noise-only
// data must name nothing; a pair the data cannot tell apart (a heavier left
// or right upper arm, seen only through the midline segments' x and z, which
// the body's mirror symmetry makes identical) must be reported as ambiguous.
//
// Each diagnosis is given a short list of candidates (the hidden one and
// distractors) to keep the suite fast; the full catalogue is the
// benchmark's (docs/diagnose.md).

#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "search/diagnose/diagnosis.hpp"
#include "search/diagnose/hidden_effect_support.hpp"

namespace fallrecon::diagnose {
namespace {

using nlohmann::json;

DiagnoseOptions test_options(const std::vector<std::string>& candidates) {
    DiagnoseOptions o;
    o.candidates.only = candidates;
    o.inverse_dynamics = false;
    o.max_effects = 1;
    o.threads = 1;
    o.profile = false;  // profile_interval_test.cpp: the naming does not depend on it, its cost would
    o.fit.screen_levels = 5;
    o.fit.screen_points_per_parameter = 4;
    o.fit.evaluations_per_parameter = 8;
    o.fit.min_evaluations = 10;
    return o;
}

struct HiddenCase {
    std::string name;
    json effect;
    std::uint64_t seed;
    std::vector<std::string> candidates;  // the first is the hidden one
    std::string parameter;                // checked parameter of the named cause
    double truth;
    double tolerance;                     // absolute
};

double parameter(const CandidateResult& r, const std::string& name) {
    for (std::size_t i = 0; i < r.candidate.parameters.size(); ++i)
        if (r.candidate.parameters[i].name == name) return r.fit.parameters[i];
    ADD_FAILURE() << "no parameter " << name;
    return std::nan("");
}

void PrintTo(const HiddenCase& h, std::ostream* os) { *os << h.name; }

class HiddenEffect : public ::testing::TestWithParam<HiddenCase> {};

TEST_P(HiddenEffect, IsNamedAtItsPlaceWithItsParameterAndAPositiveHeldOutGain) {
    const HiddenCase& h = GetParam();
    const json case_json = test::diagnosis_test_case();
    const test::HiddenData hidden = test::hidden_effect_data(case_json, h.effect, h.seed);
    DiagnoseOptions options = test_options(h.candidates);
    if (h.effect.at("type") == "push") {
        options.fit.screen_points_per_parameter = 8;
        options.fit.evaluations_per_parameter = 16;
    }
    const Diagnosis d = diagnose(case_json, "test", hidden.data, options);
    ASSERT_EQ(d.rounds.size(), 1u);
    for (const CandidateResult& r : d.rounds.front().ranked) {
        std::string p;
        for (double v : r.fit.parameters) p += std::to_string(v) + " ";
        std::printf("MEASURED %s %s gain %.1f p %.3g held chi2/n %.3f (baseline %.3f) params %s sims %d\n", h.name.c_str(),
                    r.candidate.id.c_str(), r.held_out_gain, r.test.p_value, r.fit.score.chi2_held / r.fit.score.n_held,
                    d.baseline.score.chi2_held / d.baseline.score.n_held, p.c_str(), r.fit.simulations);
    }
    const CandidateResult* named = named_cause(d);
    ASSERT_NE(named, nullptr) << d.verdict;
    EXPECT_EQ(named->candidate.id, h.candidates.front()) << d.verdict;
    EXPECT_GT(named->held_out_gain, 0.0);
    EXPECT_LT(named->test.p_value, d.rounds.front().threshold_p);
    EXPECT_NEAR(parameter(*named, h.parameter), h.truth, h.tolerance) << h.parameter;
    // The gain is at least half of the baseline's held-out excess over the
    // noise (chi2 - n). Not all of it: after the first contacts a fall is so
    // sensitive that a parameter within its tolerance can still leave 2-12
    // times the noise's chi2 (measured: 79-99.7 % of the excess removed).
    const double excess = d.baseline.score.chi2_held - d.baseline.score.n_held;
    EXPECT_GT(named->held_out_gain, 0.5 * excess);
    // The extended case holds the effect and reads back as a case.
    const json& effects = d.extended_case.at("effects");
    ASSERT_FALSE(effects.empty());
    EXPECT_EQ(effects.back().at("type"), h.effect.at("type"));
    EXPECT_NO_THROW(case_trial(case_from_json(d.extended_case, "extended")));
}

// Tolerances: a push's impulse within 10 % and its time within 10 ms; a knee
// spring within 15 %; the floor's stiffness within 0.1 in log10; a mass
// scale within 0.1; a friction coefficient within 0.05.
INSTANTIATE_TEST_SUITE_P(
    Catalogue, HiddenEffect,
    ::testing::Values(
        HiddenCase{"push_15Ns", {{"type", "push"}, {"segment", "central_torso"}, {"direction", {0, 1, 0}}, {"impulse_Ns", 15.0}, {"time_s", 0.3}},
                   11, {"push:central_torso", "push:head"}, "impulse_y_Ns", 15.0, 1.5},
        HiddenCase{"push_30Ns", {{"type", "push"}, {"segment", "central_torso"}, {"direction", {0, 1, 0}}, {"impulse_Ns", 30.0}, {"time_s", 0.3}},
                   12, {"push:central_torso", "segment_inertia:central_torso"}, "time_s", 0.3, 0.01},
        HiddenCase{"knee_2", {{"type", "joint_kelvin_voigt"}, {"joint", "right_knee"}, {"dof", "flexion"}, {"stiffness_Nm_per_deg", 2.0}},
                   13, {"joint_kelvin_voigt:right_knee/flexion", "joint_kelvin_voigt:left_knee/flexion"}, "stiffness_Nm_per_deg", 2.0, 0.3},
        HiddenCase{"knee_6", {{"type", "joint_kelvin_voigt"}, {"joint", "right_knee"}, {"dof", "flexion"}, {"stiffness_Nm_per_deg", 6.0}},
                   14, {"joint_kelvin_voigt:right_knee/flexion", "joint_kelvin_voigt:left_knee/flexion"}, "stiffness_Nm_per_deg", 6.0, 0.9},
        HiddenCase{"floor_3e4", {{"type", "contact_compliance"}, {"surface", "floor"}, {"stiffness_N_per_m", 3.0e4}},
                   15, {"contact_compliance:floor", "surface_friction:floor"}, "log10_stiffness_N_per_m", std::log10(3.0e4), 0.1},
        HiddenCase{"floor_8e4", {{"type", "contact_compliance"}, {"surface", "floor"}, {"stiffness_N_per_m", 8.0e4}},
                   16, {"contact_compliance:floor", "surface_friction:floor"}, "log10_stiffness_N_per_m", std::log10(8.0e4), 0.1},
        HiddenCase{"arm_1.8", {{"type", "segment_inertia"}, {"segment", "left_upper_arm"}, {"mass_scale", 1.8}},
                   17, {"segment_inertia:left_upper_arm", "segment_inertia:right_upper_arm"}, "mass_scale", 1.8, 0.1},
        HiddenCase{"arm_0.5", {{"type", "segment_inertia"}, {"segment", "left_upper_arm"}, {"mass_scale", 0.5}},
                   18, {"segment_inertia:left_upper_arm", "segment_inertia:right_upper_arm"}, "mass_scale", 0.5, 0.1},
        HiddenCase{"friction_0.25", {{"type", "surface_friction"}, {"surface", "floor"}, {"friction", 0.25}},
                   19, {"surface_friction:floor", "contact_compliance:floor"}, "friction", 0.25, 0.05},
        HiddenCase{"friction_0.4", {{"type", "surface_friction"}, {"surface", "floor"}, {"friction", 0.4}},
                   20, {"surface_friction:floor", "contact_compliance:floor"}, "friction", 0.4, 0.05}),
    [](const ::testing::TestParamInfo<HiddenCase>& info) {
        std::string name = info.param.name;
        for (char& c : name)
            if (c == '.') c = '_';
        return name;
    });

class NullData : public ::testing::TestWithParam<std::uint64_t> {};

// The first seed also refits a push (three parameters, the most flexible
// candidate); the others three one-parameter candidates.
TEST_P(NullData, NamesNoCause) {
    const json case_json = test::diagnosis_test_case();
    const test::HiddenData data = test::hidden_effect_data(case_json, nullptr, GetParam());
    std::vector<std::string> candidates = {"contact_compliance:floor", "segment_inertia:left_upper_arm",
                                           "joint_kelvin_voigt:right_knee/flexion"};
    if (GetParam() == 101) candidates.front() = "push:central_torso";
    const Diagnosis d = diagnose(case_json, "test", data.data, test_options(candidates));
    EXPECT_EQ(named_cause(d), nullptr) << d.verdict;
    EXPECT_FALSE(d.ambiguous);
    EXPECT_EQ(d.verdict, "no discrepancy beyond measurement noise");
    // The baseline is the truth: its chi2 per sample is the noise's.
    EXPECT_NEAR(d.baseline.score.chi2_total() / d.baseline.score.n_total(), 1.0, 0.1);
    for (const CandidateResult& r : d.rounds.at(0).ranked) EXPECT_FALSE(r.significant) << r.candidate.id;
    EXPECT_EQ(diagnosis_to_json(d).at("named_cause"), nullptr);
}

INSTANTIATE_TEST_SUITE_P(Seeds, NullData, ::testing::Values(101, 102, 103, 104, 105));

TEST(ConfoundedPair, LeftOrRightArmMassIsReportedAsAmbiguous) {
    const json case_json = test::diagnosis_test_case();
    const Diagnosis d = diagnose(case_json, "test", test::confounded_arm_data(case_json),
                                 test_options({"segment_inertia:left_upper_arm", "segment_inertia:right_upper_arm"}));
    EXPECT_TRUE(d.ambiguous) << d.verdict;
    EXPECT_EQ(named_cause(d), nullptr);
    ASSERT_EQ(d.rounds.size(), 1u);
    const DiagnosisRound& r = d.rounds.front();
    ASSERT_EQ(r.ranked.size(), 2u);
    // Both explain the data (significant), with the same mass scale.
    EXPECT_TRUE(r.ranked[0].significant);
    EXPECT_TRUE(r.ranked[1].significant);
    EXPECT_NEAR(r.ranked[0].fit.parameters[0], 2.0, 0.1);
    EXPECT_NEAR(r.ranked[1].fit.parameters[0], 2.0, 0.1);
    ASSERT_EQ(r.indistinguishable.size(), 1u);
    std::printf("MEASURED confounded: %s %.4f held chi2 %.2f, %s %.4f held chi2 %.2f, scaled difference %.3f (threshold %.2f)\n",
                r.ranked[0].candidate.id.c_str(), r.ranked[0].fit.parameters[0], r.ranked[0].fit.score.chi2_held,
                r.ranked[1].candidate.id.c_str(), r.ranked[1].fit.parameters[0], r.ranked[1].fit.score.chi2_held,
                r.indistinguishable[0].test.scaled_difference, r.indistinguishable[0].test.threshold);
    const json j = diagnosis_to_json(d);
    EXPECT_TRUE(j.at("ambiguous").get<bool>());
    EXPECT_EQ(j.at("ambiguous_candidates").size(), 2u);
}

// The same input gives the same diagnosis, whatever the thread count.
TEST(Diagnosis, IsDeterministicAcrossThreadCounts) {
    const json case_json = test::diagnosis_test_case(0.6);
    const json effect = {{"type", "joint_kelvin_voigt"}, {"joint", "right_knee"}, {"dof", "flexion"}, {"stiffness_Nm_per_deg", 4.0}};
    const test::HiddenData hidden = test::hidden_effect_data(case_json, effect, 31, false);
    DiagnoseOptions o = test_options({"joint_kelvin_voigt:right_knee/flexion", "joint_kelvin_voigt:left_knee/flexion"});
    o.profile = true;  // its two sides run in parallel
    o.threads = 1;
    const std::string one = diagnosis_to_json(diagnose(case_json, "test", hidden.data, o)).dump();
    o.threads = 2;
    const std::string two = diagnosis_to_json(diagnose(case_json, "test", hidden.data, o)).dump();
    EXPECT_EQ(one, two);
}

}  // namespace
}  // namespace fallrecon::diagnose
