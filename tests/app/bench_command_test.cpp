// fallrecon bench convergence / speed / sweep, run as the built CLI on tiny designs
// (2 levels, a few simulated milliseconds per trial).

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

namespace {

const std::string kCli = FALLRECON_CLI;
const std::string kExampleCase = std::string(FALLRECON_SOURCE_DIR) + "/cases/examples/stairwell_fall.json";

std::filesystem::path temp_file(const std::string& name) {
    const std::filesystem::path dir = std::filesystem::path(FALLRECON_TEST_TMP) / "bench_command";
    std::filesystem::create_directories(dir);
    std::filesystem::remove(dir / name);
    return dir / name;
}

int run(const std::string& arguments) {
    const int status = std::system((kCli + " " + arguments + " > /dev/null 2>&1").c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

nlohmann::json read_json(const std::filesystem::path& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
}

// A two-level (2^5-trial) convergence design of the example fall, cut at
// max_time seconds, on two threads; its JSON, or a test failure.
nlohmann::json run_tiny_convergence(const std::string& name, const std::string& max_time,
                                    const std::string& extra = "") {
    const auto out = temp_file(name);
    EXPECT_EQ(run("bench convergence --case " + kExampleCase + " --levels 2 --max-time " + max_time +
                  " --threads 2 --quiet " + extra + " --out " + out.string()),
              0);
    return read_json(out);
}

TEST(BenchCommand, ConvergenceOnATinyDesignWritesTheDocumentedKeys) {
    const nlohmann::json j = run_tiny_convergence("convergence.json", "0.05");
    EXPECT_EQ(j.at("format"), "fallrecon-bench-convergence");
    // The example case has no unknowns: the documented fallback mapping of
    // seed 003 Table 5's five unknowns applies, 2^5 trials.
    ASSERT_EQ(j.at("unknowns").size(), 5u);
    EXPECT_EQ(j.at("unknowns")[0].at("path"), "initial.x");
    EXPECT_EQ(j.at("unknowns")[4].at("path"), "initial.angular_velocity_deg_s.2");
    ASSERT_EQ(j.at("trials").size(), 32u);
    EXPECT_DOUBLE_EQ(j.at("settings")[1].at("step_s").get<double>(), 0.5 * j.at("step_s").get<double>());
    EXPECT_EQ(j.at("settings")[2].at("solver_iterations").get<int>(), 2 * j.at("solver_iterations").get<int>());
    // The fourth run is the first with every unknown nudged by 1e-9 of its range.
    EXPECT_EQ(j.at("settings")[3].at("step_s").get<double>(), j.at("step_s").get<double>());
    EXPECT_EQ(j.at("settings")[3].at("solver_iterations").get<int>(), j.at("solver_iterations").get<int>());
    EXPECT_DOUBLE_EQ(j.at("settings")[3].at("nudge_fraction_of_range").get<double>(), 1e-9);
    EXPECT_DOUBLE_EQ(j.at("settings")[0].at("nudge_fraction_of_range").get<double>(), 0.0);
    // In 0.05 s most trials have not amplified the nudge: their pose moved by
    // about the nudge itself (1e-9 of x's 1 m range, on three segments). A few
    // (10 m/s shoves at x = 1 m) already carry 1e-5 m then (docs/engine.md).
    EXPECT_LT(j.at("nudge").at("median_m").get<double>(), 1e-7);
    for (const char* key : {"step", "iterations", "nudge"}) {
        const nlohmann::json& c = j.at(key);
        EXPECT_EQ(c.at("trials").get<int>(), 32);
        EXPECT_GE(c.at("median_m").get<double>(), 0.0);
        EXPECT_GE(c.at("p90_m").get<double>(), c.at("median_m").get<double>());
        EXPECT_GE(c.at("max_m").get<double>(), c.at("p90_m").get<double>());
        EXPECT_GE(c.at("status_differs").get<int>(), 0);
    }
    // Trials in design order, each with its four runs.
    for (std::size_t t = 0; t < j.at("trials").size(); ++t) {
        const nlohmann::json& trial = j.at("trials")[t];
        EXPECT_EQ(trial.at("trial").get<std::size_t>(), t + 1);
        EXPECT_EQ(trial.at("runs").size(), 4u);
        // The nudge is applied to every trial.
        EXPECT_GT(trial.at("nudge_distance_m").get<double>(), 0.0);
        EXPECT_LE(trial.at("runs")[0].at("end_time_s").get<double>(), 0.05 + 1e-9);
    }
}

// The count within the 5 cm, on a design whose trials fall on both
// sides of it (1 s of the example fall: 1-24 cm between h and h/2), so a
// wrong count, comparison or threshold shows.
TEST(BenchCommand, ConvergenceCountsTheTrialsWithinFiveCentimetres) {
    const nlohmann::json j = run_tiny_convergence("convergence_within.json", "1");
    const std::pair<const char*, const char*> keys[] = {
        {"step", "step_distance_m"}, {"iterations", "iterations_distance_m"}, {"nudge", "nudge_distance_m"}};
    for (const auto& [comparison, per_trial] : keys) {
        long within = 0;
        for (const nlohmann::json& trial : j.at("trials")) within += trial.at(per_trial).get<double>() <= 0.05;
        EXPECT_EQ(j.at(comparison).at("within_5cm").get<long>(), within) << comparison;
    }
    const long step_within = j.at("step").at("within_5cm").get<long>();
    EXPECT_GT(step_within, 0);
    EXPECT_LT(step_within, 32);
}

// With a contact resolution set, a loaded contact's substep is r / rate
// whatever h is, so the h/2 run halves the resolution too; otherwise both
// runs would share their effective step wherever a contact is loaded.
TEST(BenchCommand, ConvergenceHalvesTheContactResolutionWithTheStep) {
    const nlohmann::json j =
        run_tiny_convergence("convergence_resolved.json", "0.02", "--set simulation.contact_resolution=0.1");
    EXPECT_DOUBLE_EQ(j.at("settings")[0].at("contact_resolution").get<double>(), 0.1);
    EXPECT_DOUBLE_EQ(j.at("settings")[1].at("contact_resolution").get<double>(), 0.05);
    EXPECT_DOUBLE_EQ(j.at("settings")[2].at("contact_resolution").get<double>(), 0.1);
    EXPECT_DOUBLE_EQ(j.at("settings")[3].at("contact_resolution").get<double>(), 0.1);
}

TEST(BenchCommand, ConvergenceResultsDoNotDependOnTheThreadCount) {
    const auto one = temp_file("one_thread.json");
    const auto two = temp_file("two_threads.json");
    const std::string common = "bench convergence --case " + kExampleCase + " --levels 2 --max-time 0.03 --quiet ";
    ASSERT_EQ(run(common + "--threads 1 --out " + one.string()), 0);
    ASSERT_EQ(run(common + "--threads 2 --out " + two.string()), 0);
    EXPECT_EQ(read_json(one).at("step"), read_json(two).at("step"));
    EXPECT_EQ(read_json(one).at("iterations"), read_json(two).at("iterations"));
    EXPECT_EQ(read_json(one).at("nudge"), read_json(two).at("nudge"));
}

TEST(BenchCommand, SpeedReportsEveryVariant) {
    const auto out = temp_file("speed.json");
    ASSERT_EQ(run("bench speed --case " + kExampleCase + " --trials 1 --max-time 0.05 --quiet --out " + out.string()), 0);
    const nlohmann::json j = read_json(out);
    EXPECT_EQ(j.at("format"), "fallrecon-bench-speed");
    ASSERT_EQ(j.at("variants").size(), 3u);
    EXPECT_EQ(j.at("variants")[0].at("variant"), "all_on");
    EXPECT_EQ(j.at("variants")[1].at("self_collision"), false);
    EXPECT_EQ(j.at("variants")[2].at("joint_limits"), false);
    for (const nlohmann::json& v : j.at("variants")) {
        EXPECT_GT(v.at("steps").get<int>(), 0);
        // The per-step cost is the trial's median over its steps.
        EXPECT_DOUBLE_EQ(v.at("median_wall_us_per_step").get<double>(),
                         1e3 * v.at("median_wall_ms").get<double>() / v.at("steps").get<double>());
    }
}

const std::string kStairwellCase = std::string(FALLRECON_SOURCE_DIR) + "/cases/stairwell/stairwell.json";

TEST(BenchCommand, SweepAlternatesThreadCountsAndFindsTheRunsIdentical) {
    const auto out = temp_file("sweep.json");
    ASSERT_EQ(run("bench sweep --case " + kStairwellCase +
                  " --levels 2 --hold omega --hold y --set simulation.max_time_s=0.05 --repeats 2 --threads 2 --quiet --out " +
                  out.string()),
              0);
    const nlohmann::json j = read_json(out);
    EXPECT_EQ(j.at("format"), "fallrecon-bench-sweep");
    EXPECT_EQ(j.at("trials"), 8);  // theta, v, x at 2 levels
    ASSERT_EQ(j.at("held").size(), 2u);
    EXPECT_EQ(j.at("held")[0].at("name"), "omega");
    EXPECT_EQ(j.at("held")[0].at("value"), 0.0);  // the middle of -10..10 deg/s
    EXPECT_EQ(j.at("varied"), nlohmann::json::array({"theta", "v", "x"}));
    ASSERT_EQ(j.at("runs").size(), 4u);
    for (int i = 0; i < 4; ++i) {
        EXPECT_EQ(j.at("runs")[i].at("threads"), i % 2 == 0 ? 2 : 1) << i;
        EXPECT_GT(j.at("runs")[i].at("wall_s").get<double>(), 0.0);
    }
    EXPECT_TRUE(j.at("bit_identical").get<bool>());
    EXPECT_TRUE(j.at("by_threads").contains("1"));
    EXPECT_TRUE(j.at("by_threads").contains("2"));
    EXPECT_GT(j.at("speed_up").get<double>(), 0.0);
    int counted = 0;
    for (const auto& [status, n] : j.at("status_counts").items()) counted += n.get<int>();
    EXPECT_EQ(counted, 8);
}

TEST(BenchCommand, SweepHoldingAnUnknownTheCaseLacksIsAnInputError) {
    EXPECT_EQ(run("bench sweep --case " + kStairwellCase + " --levels 2 --hold bogus --quiet"), 2);
}

TEST(BenchCommand, AnUnwritableOutIsAnInputErrorAndLeavesNoFile) {
    const std::string out = std::string(FALLRECON_TEST_TMP) + "/bench_command/no_such_folder/speed.json";
    EXPECT_EQ(run("bench speed --case " + kExampleCase + " --trials 1 --max-time 0.05 --quiet --out " + out), 2);
    EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(BenchCommand, BadLevelsIsAUsageError) {
    EXPECT_EQ(run("bench convergence --case " + kExampleCase + " --levels 1"), 2);
}

}  // namespace
