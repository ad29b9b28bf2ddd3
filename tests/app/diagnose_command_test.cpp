// fallrecon diagnose: a hidden knee spring named from synth data through the
// CLI, an extended case that fallrecon simulate accepts, and bad input
// (exit code 2, nothing written).

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_run.hpp"

namespace fallrecon {
namespace {

namespace fs = std::filesystem;

// The exit code; stdout and stderr together into `output`.
int run(const std::string& arguments, std::string* output = nullptr) {
    const test::CliRun r = test::run_cli(arguments);
    if (output) *output = r.output;
    return r.exit_code;
}

fs::path scratch(const std::string& name) {
    const fs::path dir = fs::path(FALLRECON_TEST_TMP) / "diagnose" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

// The first 0.6 s of the test fall (standing, pushed forward): knees bend, nothing is hit yet.
fs::path write_case(const fs::path& dir) {
    const fs::path path = dir / "case.json";
    std::ofstream(path) << R"({
      "schema": "fallrecon.case/1", "name": "diagnose_cli",
      "body": {"builder": "android", "height_m": 1.75, "mass_kg": 75.0, "sex": "male"},
      "scene": {"surfaces": [{"name": "floor", "type": "plane", "point_m": [0, 0, 0], "normal": [0, 0, 1]}]},
      "initial": {"push": {"segment": "central_torso", "direction": [1, 0, 0], "speed": 1.5}},
      "simulation": {"step_s": 0.004166666666666667, "max_time_s": 0.6}
    })";
    return path;
}

nlohmann::json read_json(const fs::path& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
}

TEST(DiagnoseCommand, NamesAHiddenKneeSpringAndWritesAnExtendedCaseThatSimulates) {
    const fs::path dir = scratch("knee");
    const fs::path c = write_case(dir);
    std::string output;
    ASSERT_EQ(run("synth " + c.string() + R"( --effect '{"type": "joint_kelvin_voigt", "joint": "left_knee", )"
                  R"("dof": "flexion", "stiffness_Nm_per_deg": 5}' --rate 100 --seed 3 --quiet --out )" +
                      (dir / "data").string(),
                  &output),
              0)
        << output;
    const std::string data = " --data " + (dir / "data" / "trajectory.csv").string();
    ASSERT_EQ(run("diagnose " + c.string() + data +
                      " --candidate joint_kelvin_voigt:left_knee/flexion --candidate joint_kelvin_voigt:right_knee/flexion"
                      " --no-inverse-dynamics --max-effects 1 --evals 8 --refit-top 1 --threads 1 --quiet --out " +
                      (dir / "out").string(),
                  &output),
              0)
        << output;
    const nlohmann::json d = read_json(dir / "out" / "diagnosis.json");
    ASSERT_TRUE(d.at("named_cause").is_object()) << d.at("verdict");
    EXPECT_EQ(d["named_cause"]["id"], "joint_kelvin_voigt:left_knee/flexion");
    EXPECT_NEAR(d["named_cause"]["parameters"][0]["value"].get<double>(), 5.0, 0.75);
    EXPECT_GT(d.at("held_out_gain").get<double>(), 0.0);
    EXPECT_EQ(d["rounds"][0]["candidates"].size(), 2u);
    // --refit-top 1: both screened, the named one refitted, the other not (unless promoted).
    EXPECT_EQ(d["rounds"][0]["refit_top"], 1);
    EXPECT_EQ(d["rounds"][0]["candidates"][0]["fit_stage"], "refitted");
    EXPECT_EQ(d["rounds"][0]["candidates_refitted"].get<int>(),
              d["rounds"][0]["candidates"][1]["fit_stage"] == "refitted" ? 2 : 1);
    EXPECT_TRUE(d["baseline"]["residuals"]["where_and_when"].is_array());
    // The report: the ranking table with both candidates and the residual plots.
    std::ifstream report_file(dir / "out" / "report.html");
    const std::string report((std::istreambuf_iterator<char>(report_file)), std::istreambuf_iterator<char>());
    EXPECT_NE(report.find("id=\"diagnosis-round-1\""), std::string::npos);
    EXPECT_NE(report.find("joint_kelvin_voigt:right_knee/flexion"), std::string::npos);
    EXPECT_NE(report.find("<svg"), std::string::npos);
    EXPECT_NE(report.find("Every candidate was screened"), std::string::npos);
    // The named cause's profile interval: in the JSON (holding the fitted value) and in the report's table.
    const nlohmann::json& q = d["named_cause"]["parameters"][0];
    ASSERT_TRUE(q.at("ci95").is_array());
    EXPECT_LE(q["ci95"][0].get<double>(), q["value"].get<double>());
    EXPECT_GE(q["ci95"][1].get<double>(), q["value"].get<double>());
    EXPECT_TRUE(q.at("profile").at("points").is_array());
    EXPECT_NE(report.find("id=\"diagnosis-named-causes\""), std::string::npos);
    const nlohmann::json extended = read_json(dir / "out" / "extended_case.json");
    ASSERT_EQ(extended.at("effects").size(), 1u);
    EXPECT_EQ(extended["effects"][0]["type"], "joint_kelvin_voigt");
    EXPECT_EQ(run("simulate " + (dir / "out" / "extended_case.json").string() + " --quiet --out " + (dir / "sim").string(),
                  &output),
              0)
        << output;
}

TEST(DiagnoseCommand, BadInputExitsTwoAndWritesNothing) {
    const fs::path dir = scratch("bad");
    const fs::path c = write_case(dir);
    std::string output;
    ASSERT_EQ(run("synth " + c.string() + " --rate 50 --seed 1 --quiet --out " + (dir / "data").string(), &output), 0) << output;
    const std::string data = " --data " + (dir / "data" / "trajectory.csv").string() + " --out " + (dir / "out").string();
    EXPECT_EQ(run("diagnose " + c.string() + data + " --candidate push:tail", &output), 2) << output;
    EXPECT_NE(output.find("--candidate"), std::string::npos) << output;
    EXPECT_EQ(run("diagnose " + c.string() + data + " --split sideways", &output), 2) << output;
    EXPECT_NE(output.find("--split"), std::string::npos) << output;
    EXPECT_EQ(run("diagnose " + c.string() + data + " --types gravity", &output), 2) << output;
    EXPECT_EQ(run("diagnose " + c.string() + data + " --refit-top -1", &output), 2) << output;
    EXPECT_NE(output.find("--refit-top"), std::string::npos) << output;
    EXPECT_EQ(run("diagnose " + c.string() + " --data " + (dir / "none.csv").string() + " --out " + (dir / "out").string(),
                  &output),
              2)
        << output;
    EXPECT_FALSE(fs::exists(dir / "out" / "diagnosis.json"));
    EXPECT_FALSE(fs::exists(dir / "out" / "extended_case.json"));
    EXPECT_FALSE(fs::exists(dir / "out" / "report.html"));
}

}  // namespace
}  // namespace fallrecon
