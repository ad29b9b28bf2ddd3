// fallrecon simulate --nudge K, run as the built CLI: the same fall again with
// x, y moved by 1 nm and the heading by 1e-9 rad, and how far each segment's
// end moves (app/simulation_nudge.hpp).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_run.hpp"

namespace {

namespace fs = std::filesystem;
using fallrecon::test::run_cli;

const std::string kFloorDrop = std::string(FALLRECON_SOURCE_DIR) + "/cases/examples/floor_drop.json";

fs::path fresh_dir(const std::string& name) {
    const fs::path dir = fs::path(FALLRECON_TEST_TMP) / "simulation_nudge" / name;
    fs::remove_all(dir);
    return dir;
}

nlohmann::json read_json(const fs::path& file) {
    std::ifstream in(file);
    return nlohmann::json::parse(in);
}

TEST(SimulateNudge, WritesEveryRunWithItsSignsAndTheLargestMovePerSegment) {
    const fs::path out = fresh_dir("drop");
    const auto r = run_cli("simulate " + kFloorDrop + " --set simulation.max_time_s=0.05 --nudge 3 --out " + out.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("nudged 3 times"), std::string::npos) << r.output;
    const nlohmann::json j = read_json(out / "nudge.json");
    EXPECT_EQ(j.at("format"), "fallrecon-nudge");
    EXPECT_EQ(j.at("count").get<int>(), 3);
    ASSERT_EQ(j.at("runs").size(), 3u);
    // All up, all down, alternating.
    const double signs[3][3] = {{1, 1, 1}, {-1, -1, -1}, {1, -1, 1}};
    for (int k = 0; k < 3; ++k) {
        const nlohmann::json& run = j.at("runs")[k];
        EXPECT_DOUBLE_EQ(run.at("dx_m").get<double>(), signs[k][0] * 1e-9);
        EXPECT_DOUBLE_EQ(run.at("dy_m").get<double>(), signs[k][1] * 1e-9);
        EXPECT_DOUBLE_EQ(run.at("dheading_rad").get<double>(), signs[k][2] * 1e-9);
        EXPECT_EQ(run.at("status"), "time_limit");
    }
    // 0.05 s of a drop has no contact yet to amplify the nudge: every segment
    // ends about a nanometre away (position plus heading times its lever arm),
    // and not exactly where the unmoved run ends.
    const nlohmann::json& moved = j.at("max_distance_m");
    ASSERT_EQ(moved.size(), 15u);
    for (const auto& [segment, distance] : moved.items()) {
        EXPECT_GT(distance.get<double>(), 1e-10) << segment;
        EXPECT_LT(distance.get<double>(), 1e-8) << segment;
    }
}

TEST(SimulateNudge, IsOffByDefaultAndRejectsANegativeCount) {
    const fs::path out = fresh_dir("off");
    ASSERT_EQ(run_cli("simulate " + kFloorDrop + " --set simulation.max_time_s=0.02 --quiet --out " + out.string()).exit_code,
              0);
    EXPECT_TRUE(fs::exists(out / "result.json"));
    EXPECT_FALSE(fs::exists(out / "nudge.json"));
    EXPECT_EQ(run_cli("simulate " + kFloorDrop + " --nudge -1 --out " + fresh_dir("negative").string()).exit_code, 2);
}

}  // namespace
