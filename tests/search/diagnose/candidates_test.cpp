// The diagnosis's candidates (search/diagnose/candidates.hpp), here the
// grouped mass error `limb_inertia`: one scale for every segment distal to a
// joint. Its subtrees come from the body's joint tree, so they are checked on
// the three kinds of body the repository ships (the 15-segment android, seed
// 002's 13-segment planar Dempster body, seed 000's 3-link body); the effect
// it writes must apply to exactly those segments; and a diagnosis of data made
// with a whole arm heavier must name the limb, not one of its segments.

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "body/android_builder.hpp"
#include "body/body_json.hpp"
#include "fallrecon/effects.hpp"
#include "scene/case_json.hpp"
#include "search/diagnose/candidates.hpp"
#include "search/diagnose/diagnosis.hpp"
#include "search/diagnose/hidden_effect_support.hpp"

namespace fallrecon::diagnose {
namespace {

using nlohmann::json;
using Names = std::vector<std::string>;

const BodyModel& android() {
    static const BodyModel body = build_android(Subject{});
    return body;
}

BodyModel seed_body(const std::string& relative) {
    return load_body_file(std::string(FALLRECON_SOURCE_DIR) + "/cases/seeds/" + relative);
}

// The joints at which the catalogue proposes limb_inertia, in body order.
Names limb_candidates(const BodyModel& body) {
    CandidateOptions options;
    options.types = {"limb_inertia"};
    const std::vector<Candidate> candidates =
        propose_candidates(body, Scene{}, MeasuredData{}, SimulationResult{}, ResidualSummary{}, nullptr, 1.0, options);
    Names out;
    for (const Candidate& c : candidates) {
        EXPECT_EQ(c.type, "limb_inertia");
        EXPECT_EQ(c.id, "limb_inertia:" + c.location);
        out.push_back(c.location);
    }
    return out;
}

Names sorted(Names v) {
    std::sort(v.begin(), v.end());
    return v;
}

TEST(LimbInertia, SubtreesOfTheAndroid) {
    const BodyModel& body = android();
    EXPECT_EQ(distal_segments(body, "left_shoulder"), (Names{"left_upper_arm", "left_lower_arm"}));
    EXPECT_EQ(distal_segments(body, "right_shoulder"), (Names{"right_upper_arm", "right_lower_arm"}));
    EXPECT_EQ(sorted(distal_segments(body, "left_hip")), sorted({"left_upper_leg", "left_lower_leg", "left_foot"}));
    EXPECT_EQ(sorted(distal_segments(body, "right_knee")), sorted({"right_lower_leg", "right_foot"}));
    EXPECT_EQ(distal_segments(body, "left_elbow"), (Names{"left_lower_arm"}));
    EXPECT_EQ(sorted(distal_segments(body, "lower_neck")), sorted({"neck", "head"}));
    // The thoracic spine carries the upper torso and everything above it.
    EXPECT_EQ(sorted(distal_segments(body, "thoracic_spine")),
              sorted({"upper_torso", "neck", "head", "right_upper_arm", "right_lower_arm", "left_upper_arm", "left_lower_arm"}));
    EXPECT_THROW(distal_segments(body, "tail"), std::invalid_argument);
}

TEST(LimbInertia, ProposedAtEveryJointCarryingTwoOrMoreSegments) {
    // Android (root lower_torso): not at the elbows, ankles or upper neck (one segment each).
    EXPECT_EQ(sorted(limb_candidates(android())),
              sorted({"lumbar_spine", "thoracic_spine", "lower_neck", "right_shoulder", "left_shoulder", "right_hip",
                      "left_hip", "right_knee", "left_knee"}));
    // Seed 002's Dempster body (root torso_head): the arms hang from the
    // shoulders (upper arm, forearm, hand), and the elbows carry two.
    const BodyModel dempster = seed_body("backward_fall/body.json");
    EXPECT_EQ(sorted(limb_candidates(dempster)),
              sorted({"right_hip", "right_knee", "right_shoulder", "right_elbow", "left_hip", "left_knee", "left_shoulder",
                      "left_elbow"}));
    EXPECT_EQ(distal_segments(dempster, "left_shoulder"), (Names{"left_upper_arm", "left_lower_arm", "left_hand"}));
    EXPECT_EQ(distal_segments(dempster, "right_shoulder"), (Names{"right_upper_arm", "right_lower_arm", "right_hand"}));
    // Seed 000's 3-link body, its root the pinned foot: ankle (shank, thigh, trunk) and knee; the hip carries the trunk only.
    const BodyModel three_link = seed_body("sideways_fall/subject_1.body.json");
    EXPECT_EQ(limb_candidates(three_link), (Names{"ankle", "knee"}));
    EXPECT_EQ(distal_segments(three_link, "ankle"), (Names{"shank", "thigh", "trunk"}));
}

TEST(LimbInertia, NeverForOneSegmentOrASubtreeHoldingTheRoot) {
    const BodyModel& body = android();
    EXPECT_THROW(make_candidate("limb_inertia", "left_elbow", body, Scene{}, 1.0), std::invalid_argument);
    EXPECT_THROW(make_candidate("limb_inertia", "right_ankle", body, Scene{}, 1.0), std::invalid_argument);
    EXPECT_THROW(make_candidate("limb_inertia", "tail", body, Scene{}, 1.0), std::invalid_argument);
    // In a tree hung from its root no joint's subtree holds the root; a body
    // whose declared root is a limb segment would put it in one. Then the
    // limb's scale would be the root's too, a whole-body change: not proposed.
    BodyModel rooted_in_arm = body;
    rooted_in_arm.root = "left_lower_arm";
    EXPECT_FALSE(is_limb_joint(rooted_in_arm, "left_shoulder"));
    EXPECT_THROW(make_candidate("limb_inertia", "left_shoulder", rooted_in_arm, Scene{}, 1.0), std::invalid_argument);
    const Names proposed = limb_candidates(rooted_in_arm);
    EXPECT_EQ(std::count(proposed.begin(), proposed.end(), "left_shoulder"), 0);
    EXPECT_EQ(std::count(proposed.begin(), proposed.end(), "right_shoulder"), 1);
}

TEST(LimbInertia, WritesOneSegmentInertiaPerSegmentWithOneScale) {
    const Candidate c = make_candidate("limb_inertia", "left_hip", android(), Scene{}, 1.0);
    const Candidate single = make_candidate("segment_inertia", "left_upper_leg", android(), Scene{}, 1.0);
    EXPECT_EQ(c.id, "limb_inertia:left_hip");
    EXPECT_EQ(c.location, "left_hip");
    EXPECT_NE(c.origin.find("left_upper_leg, left_lower_leg, left_foot"), std::string::npos) << c.origin;
    ASSERT_EQ(c.parameters.size(), 1u);
    EXPECT_EQ(c.parameters[0].name, "mass_scale");
    EXPECT_EQ(c.parameters[0].start, 1.0);  // no effect
    EXPECT_EQ(c.parameters[0].min, single.parameters[0].min);
    EXPECT_EQ(c.parameters[0].max, single.parameters[0].max);
    const json effects = c.make_effect({1.25});
    EXPECT_EQ(effects, json::parse(R"([
      {"type": "segment_inertia", "segment": "left_upper_leg", "mass_scale": 1.25},
      {"type": "segment_inertia", "segment": "left_lower_leg", "mass_scale": 1.25},
      {"type": "segment_inertia", "segment": "left_foot", "mass_scale": 1.25}])"));
    // In a case, they scale the leg's three masses and nothing else.
    json case_json = test::diagnosis_test_case();
    case_json["effects"] = effects;
    const CaseTrial trial = case_trial(case_from_json(case_json, "limb"));
    const Names leg = {"left_upper_leg", "left_lower_leg", "left_foot"};
    for (const Segment& s : android().segments) {
        const double scale = std::count(leg.begin(), leg.end(), s.name) ? 1.25 : 1.0;
        EXPECT_NEAR(trial.body.find_segment(s.name)->mass_kg, scale * s.mass_kg, 1e-12) << s.name;
    }
    // Two limbs with one scale: "left_shoulder+right_shoulder" (both arms); not overlapping ones.
    const Candidate arms = make_candidate("limb_inertia", "left_shoulder+right_shoulder", android(), Scene{}, 1.0);
    Names both;
    for (const json& e : arms.make_effect({1.3})) {
        EXPECT_EQ(e.at("mass_scale").get<double>(), 1.3);
        both.push_back(e.at("segment").get<std::string>());
    }
    EXPECT_EQ(both, (Names{"left_upper_arm", "left_lower_arm", "right_upper_arm", "right_lower_arm"}));
    EXPECT_THROW(make_candidate("limb_inertia", "left_hip+left_knee", android(), Scene{}, 1.0), std::invalid_argument);
    EXPECT_THROW(make_candidate("limb_inertia", "left_shoulder+", android(), Scene{}, 1.0), std::invalid_argument);
    // --candidate and --types reach it.
    CandidateOptions only;
    only.only = {"limb_inertia:left_shoulder", "segment_inertia:left_upper_arm"};
    const std::vector<Candidate> requested =
        propose_candidates(android(), Scene{}, MeasuredData{}, SimulationResult{}, ResidualSummary{}, nullptr, 1.0, only);
    ASSERT_EQ(requested.size(), 2u);
    EXPECT_EQ(requested[0].id, "limb_inertia:left_shoulder");
    EXPECT_EQ(requested[0].make_effect({0.8}).size(), 2u);
    const auto& types = proposed_types();
    const auto at = std::find(types.begin(), types.end(), "limb_inertia");
    ASSERT_NE(at, types.end());
    EXPECT_EQ(*(at - 1), "segment_inertia");  // catalogue order: after the single segment's
}

// Data of the diagnosis test fall with the whole left arm 1.5 times heavier
// (upper arm and forearm: the android has no hand). Against the limb and each
// of its segments alone, the diagnosis must name the limb with its scale.
TEST(LimbInertia, DiagnosisNamesAHeavierWholeArm) {
    const json case_json = test::diagnosis_test_case();
    json hidden_case = case_json;
    hidden_case["effects"] = json::array();
    for (const char* s : {"left_upper_arm", "left_lower_arm"})
        hidden_case["effects"].push_back({{"type", "segment_inertia"}, {"segment", s}, {"mass_scale", 1.5}});
    const test::HiddenData hidden = test::hidden_effect_data(hidden_case, nullptr, 41);

    DiagnoseOptions o;
    o.candidates.only = {"limb_inertia:left_shoulder", "segment_inertia:left_upper_arm", "segment_inertia:left_lower_arm"};
    o.inverse_dynamics = false;
    o.max_effects = 1;
    o.threads = 1;
    o.uncertainty = false;  // the intervals are diagnosis_test.cpp's; here the candidate
    o.fit.screen_levels = 5;
    o.fit.screen_points_per_parameter = 4;
    o.fit.evaluations_per_parameter = 8;
    o.fit.min_evaluations = 10;
    const Diagnosis d = diagnose(case_json, "test", hidden.data, o);
    ASSERT_EQ(d.rounds.size(), 1u);
    for (const CandidateResult& r : d.rounds.front().ranked)
        std::printf("MEASURED limb %s scale %.4f gain %.1f p %.3g held chi2/n %.3f (baseline %.3f) sims %d\n",
                    r.candidate.id.c_str(), r.fit.parameters.at(0), r.held_out_gain, r.test.p_value,
                    r.fit.score.chi2_held / r.fit.score.n_held, d.baseline.score.chi2_held / d.baseline.score.n_held,
                    r.fit.simulations);
    const CandidateResult* named = named_cause(d);
    ASSERT_NE(named, nullptr) << d.verdict;
    EXPECT_EQ(named->candidate.id, "limb_inertia:left_shoulder") << d.verdict;
    EXPECT_FALSE(d.ambiguous) << d.verdict;
    // Measured 1.534 with this budget for each of the noise seeds 41-48 (and
    // 1.513 with the default budget): the error is the short fit's on a
    // chi2 that is rugged in a mass (docs/diagnose.md, "Refit"), not the
    // noise's. The tolerance, 0.05, is 1.5 times it and half of the one
    // segment's (diagnosis_test.cpp); the arm's segments alone fit 1.87 and 1.95.
    EXPECT_NEAR(named->fit.parameters.at(0), 1.5, 0.05);
    EXPECT_GT(named->held_out_gain, 0.5 * (d.baseline.score.chi2_held - d.baseline.score.n_held));
    // The extended case holds the limb's two effects with the fitted scale.
    const json& effects = d.extended_case.at("effects");
    ASSERT_GE(effects.size(), 2u);
    for (std::size_t i = effects.size() - 2; i < effects.size(); ++i) {
        EXPECT_EQ(effects[i].at("type"), "segment_inertia");
        EXPECT_EQ(effects[i].at("mass_scale").get<double>(), named->fit.parameters.at(0));
    }
    EXPECT_NO_THROW(case_trial(case_from_json(d.extended_case, "extended")));
}

}  // namespace
}  // namespace fallrecon::diagnose
