// Issue 8's diagnose step on seed 001's own data (cases/seeds/sideways_fall/
// README.md, "diagnose"): subject 1's passive baseline with a generic pad,
// against the measured angles (Appendix B) and the measured peak force
// (Table 3). It names the knee spring, not the pad's compliance, for the
// reason the README gives (the force is training data only; the held-out
// knee angles do not depend on the pad). The figures checked are the ones
// measured with every proposed candidate; the test refits the knee spring
// and the pad's compliance only.

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"

namespace fallrecon::test {
namespace {

namespace fs = std::filesystem;

TEST(DiagnoseSeedsSideways, Subject1NamesTheKneeSpringAndNotThePad) {
    const fs::path out = fs::temp_directory_path() / "fallrecon_diagnose_seeds_sideways";
    fs::remove_all(out);
    const std::string here = std::string(FALLRECON_SOURCE_DIR) + "/cases/seeds/sideways_fall/";
    const CliRun r = run_cli("diagnose " + here + "subject_1.generic_tissue.json --data " + here +
                             "subject_1.diagnose_angles.csv " + here +
                             "subject_1.peak_force.json --candidate joint_kelvin_voigt:knee/flexion"
                             " --candidate contact_compliance:pad --max-effects 1 --threads 1 --quiet --out " +
                             out.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::ifstream in(out / "diagnosis.json");
    const nlohmann::json d = nlohmann::json::parse(in);
    // The generic pad over-predicts the measured 1901 N (README: 2888 N, +10.4 sigma).
    bool force_departs = false;
    for (const auto& c : d["baseline"]["residuals"]["channels"])
        if (c["name"] == "peak_force_N:trunk") force_departs = c["rms_sigma"].get<double>() > 5.0;
    EXPECT_TRUE(force_departs);
    ASSERT_TRUE(d["named_cause"].is_object()) << d["verdict"];
    EXPECT_EQ(d["named_cause"]["id"], "joint_kelvin_voigt:knee/flexion");
    const nlohmann::json& k = d["named_cause"]["parameters"][0];
    EXPECT_NEAR(k["value"].get<double>(), 0.60, 0.05);  // README: 0.60 N m/deg
    EXPECT_LE(k["ci95"][0].get<double>(), k["value"].get<double>());
    EXPECT_GE(k["ci95"][1].get<double>(), k["value"].get<double>());
    EXPECT_GT(d["held_out_gain_fraction"].get<double>(), 0.7);  // README: 78 %
    // The pad's compliance goes to its lower bound and is not significant on the held-out angles.
    for (const auto& c : d["rounds"][0]["candidates"])
        if (c["id"] == "contact_compliance:pad") {
            EXPECT_FALSE(c["significant"].get<bool>());
            EXPECT_LT(c["parameters"]["log10_stiffness_N_per_m"].get<double>(), 3.4);
        }
    fs::remove_all(out);
}

}  // namespace
}  // namespace fallrecon::test
