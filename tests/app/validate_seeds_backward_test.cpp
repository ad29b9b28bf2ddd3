// `fallrecon validate --seeds 002` on the backward-fall study
// (cases/seeds/backward_fall, README there), run as the built binary. The
// experiment is the engine's own (seed 002's raw data are not published),
// generated from the study's cases with a fixed seed, so the paper's method
// is tested against a known truth:
// - each case's delta (eq. 24) of the left foot's vertical ground reaction
//   is at most the paper's figure (0.0841 arm swings, 0.0227 two pulls,
//   0.0248 one pull): the experiment's body is the model's, so only the
//   noise and the window are left, and the paper reached its figure on a
//   real subject with those and more;
// - the error is what the markers' noise predicts through the fit (the
//   method adds no bias of its own), and without noise it nearly vanishes;
// - the horizontal component is much worse than the vertical (the paper's
//   finding);
// - arms heavier than Dempster's in the generating body make delta worse,
//   most for the arm swings;
// - the generated experiment is what the cases say: she recovers from the
//   mild pull and falls after the strong ones, the plates' forces balance
//   the engine's momentum, the motion stays planar.
// (The text table is printed by the `validate --seeds` run of
// validate_seeds_test.cpp, which runs every study.)
// - step 4, reduced (README.md, "diagnose"): `diagnose` of the heavy-armed
//   subject's arm swings names both arms' inertia with one scale, not one
//   forearm, and the scale is the generating body's.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "seed_study_support.hpp"

namespace {

using nlohmann::json;

const json& backward_fall() {
    static const json study = fallrecon::test::run_seed_study("002");
    return study;
}

const json& study_case(const std::string& name) {
    for (const json& c : backward_fall().at("cases"))
        if (c.at("case") == name) return c;
    static const json none;
    ADD_FAILURE() << "no case " << name;
    return none;
}

json study_file() { return fallrecon::test::seed_study_file("backward_fall"); }

TEST(ValidateSeedsBackwardFall, DeltaVerticalAtMostThePapersForEveryCase) {
    const json& study = backward_fall();
    ASSERT_EQ(study.at("study"), "backward_fall");
    const json paper = study_file();
    ASSERT_EQ(study.at("cases").size(), 3u);
    for (const json& entry : paper.at("cases")) {
        const json& c = study_case(entry.at("name").get<std::string>());
        EXPECT_EQ(c.at("paper_delta_vertical"), entry.at("paper_delta_vertical"));
        const double delta = c.at("delta_vertical").get<double>();
        ASSERT_TRUE(std::isfinite(delta)) << entry.at("name");
        EXPECT_EQ(c.at("within_tolerance").get<bool>(), delta <= c.at("paper_delta_vertical").get<double>());
        EXPECT_LE(delta, c.at("paper_delta_vertical").get<double>()) << entry.at("name");
        // delta is of the left plate's recorded force over the analysed samples (eq. 24).
        const json& r = c.at("dempster_body").at("reconstruction");
        EXPECT_NEAR(delta, r.at("rms_error_vertical_N").get<double>() / r.at("rms_left_vertical_N").get<double>(), 1e-12);
        EXPECT_GT(r.at("samples").get<int>(), 500) << entry.at("name");
        // The left foot carries about half the weight (52 kg).
        EXPECT_NEAR(r.at("rms_left_vertical_N").get<double>(), 0.5 * 51.984 * 9.81, 30.0) << entry.at("name");
    }
}

TEST(ValidateSeedsBackwardFall, ErrorIsTheNoisesThroughTheFit) {
    for (const json& c : backward_fall().at("cases")) {
        const std::string name = c.at("case").get<std::string>();
        // Our RMS error against the noise-only prediction (the markers' sigma
        // through the quadratic fit's second derivative and the masses, and
        // the plates' noise): measured 0.93-1.19.
        const double ratio = c.at("error_over_noise_prediction").get<double>();
        EXPECT_GT(ratio, 0.7) << name;
        EXPECT_LT(ratio, 1.5) << name;
        // Without noise only the window's bias is left: measured 0.0014-0.0064.
        const double exact = c.at("dempster_body").at("reconstruction_noise_free").at("delta_vertical").get<double>();
        EXPECT_LT(exact, 0.01) << name;
        EXPECT_LT(exact, 0.5 * c.at("delta_vertical").get<double>()) << name;
        // Shorter windows amplify the noise: delta falls from N = 3 to N = 20.
        const json& sweep = c.at("dempster_body").at("window_sweep");
        for (std::size_t i = 1; i < sweep.size(); ++i)
            if (sweep[i].at("window_half_width_samples").get<int>() <= 20)
                EXPECT_LT(sweep[i].at("delta_vertical").get<double>(), sweep[i - 1].at("delta_vertical").get<double>()) << name;
    }
}

TEST(ValidateSeedsBackwardFall, HorizontalComponentMuchWorseThanVertical) {
    for (const json& c : backward_fall().at("cases")) {
        const json& r = c.at("dempster_body").at("reconstruction");
        EXPECT_GT(r.at("delta_horizontal").get<double>(), 5.0 * r.at("delta_vertical").get<double>()) << c.at("case");
    }
}

TEST(ValidateSeedsBackwardFall, HeavierArmsThanDempstersDegradeDelta) {
    EXPECT_EQ(backward_fall().at("arm_mass_error").get<double>(), 0.3);
    for (const json& c : backward_fall().at("cases")) {
        const std::string name = c.at("case").get<std::string>();
        const double base = c.at("dempster_body").at("reconstruction_noise_free").at("delta_vertical").get<double>();
        const double arms = c.at("heavy_arms").at("reconstruction_noise_free").at("delta_vertical").get<double>();
        // Same motion's noise-free record: the arms' inertia error alone. Measured x1.4 (falls) to x6.5 (swings).
        EXPECT_GT(arms, 1.2 * base) << name;
        if (name == "arm_swings") EXPECT_GT(arms, 3.0 * base);
        // With the same noise, the heavier arms' delta is larger too.
        EXPECT_GT(c.at("heavy_arms").at("reconstruction").at("delta_vertical").get<double>(), c.at("delta_vertical").get<double>())
            << name;
    }
}

TEST(ValidateSeedsBackwardFall, GeneratedExperimentIsWhatTheCasesSay) {
    const json& arms = study_case("arm_swings").at("dempster_body").at("outcome");
    const json& single = study_case("single_pull").at("dempster_body").at("outcome");
    const json& two = study_case("two_pulls").at("dempster_body").at("outcome");
    EXPECT_FALSE(arms.at("fell").get<bool>());
    EXPECT_TRUE(single.at("fell").get<bool>());
    EXPECT_TRUE(two.at("fell").get<bool>());
    ASSERT_EQ(two.at("between_pulls").size(), 1u);
    EXPECT_TRUE(two.at("between_pulls").at(0).at("recovered").get<bool>());
    // She falls after the second pull, not the first.
    const double second = study_file().at("cases").at(1).at("pulls").at(1).at("start_s").get<double>();
    EXPECT_GT(two.at("torso_past_30_deg_s").get<double>(), second);
    for (const json& c : backward_fall().at("cases"))
        for (const char* variant : {"dempster_body", "heavy_arms"}) {
            const json& g = c.at(variant).at("generation");
            // The plates' normal forces against the engine's own momentum balance: measured 0.07-0.56 N RMS.
            EXPECT_LT(g.at("plates_vs_momentum_vertical_rms_N").get<double>(), 0.005 * g.at("total_vertical_rms_N").get<double>())
                << c.at("case") << " " << variant;
            EXPECT_LT(g.at("out_of_plane_max_m").get<double>(), 1e-3) << c.at("case") << " " << variant;
            // Markers at 250 Hz, plates at 500 Hz over the same record.
            EXPECT_NEAR(g.at("plate_samples").get<double>(), 2.0 * g.at("marker_frames").get<double>(), 2.0);
        }
}

// Step 4 reduced to keep it fast (the full run, every candidate over the
// 4 s record, takes minutes: README.md): the first 2.3 s of the arm swings
// (the departures are at 1.3-2.2 s), the grouped candidate against the
// forearm that the per-segment catalogue names, a small refit budget.
TEST(ValidateSeedsBackwardFall, DiagnoseNamesBothArmsInertiaWithTheGeneratingScale) {
    namespace fs = std::filesystem;
    const fs::path dir = fs::path(FALLRECON_TEST_TMP) / "backward_fall_heavy_arms";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string here = std::string(FALLRECON_SOURCE_DIR) + "/cases/seeds/backward_fall/";
    const fs::path data = dir / "data";
    fallrecon::test::CliRun r = fallrecon::test::run_cli(
        "synth " + here + "arm_swings_heavy_arms.json --noise 0.001 --force-noise 0.5 --rate 250 --seed 2002 "
        "--set simulation.max_time_s=2.3 --quiet --out " + data.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const std::string diagnose = "diagnose " + here + "arm_swings.json --data " + (data / "markers.trc").string() + " " +
                                 (data / "markers.json").string() + " " + (data / "forces.csv").string() +
                                 " --threads 1 --max-effects 1 --wald-only --no-inverse-dynamics --evals 6 --quiet";
    // A wrist carries one segment (the hand): not a limb; nothing is written.
    r = fallrecon::test::run_cli(diagnose + " --candidate limb_inertia:right_wrist --out " + (dir / "bad").string());
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_FALSE(fs::exists(dir / "bad" / "diagnosis.json"));
    r = fallrecon::test::run_cli(diagnose +
                                 " --candidate limb_inertia:left_shoulder+right_shoulder"
                                 " --candidate segment_inertia:right_lower_arm --out " + (dir / "out").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::ifstream in(dir / "out" / "diagnosis.json");
    const json d = json::parse(in);
    ASSERT_TRUE(d.at("named_cause").is_object()) << d.at("verdict");
    EXPECT_EQ(d["named_cause"]["id"], "limb_inertia:left_shoulder+right_shoulder");
    // The arms were 30 % heavier: measured 1.2995 here (1.2785 over the
    // whole record with the default budget). The tolerance, 0.05, is the
    // limb's in candidates_test.cpp; the forearm alone fits 1.716 here.
    EXPECT_NEAR(d["named_cause"]["parameters"][0]["value"].get<double>(), 1.3, 0.05);
    EXPECT_EQ(d["named_cause"]["effects"].size(), 6u);  // upper arm, forearm, hand of each side
    // Measured 0.89 of the baseline's held-out chi2 removed; what is left is
    // mostly the plates: the torso of the generating body was lighter by the
    // arms' extra mass, which the candidate does not take away.
    EXPECT_GT(d.at("held_out_gain_fraction").get<double>(), 0.5);
}

}  // namespace
