#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "fallrecon/error.hpp"
#include "html/html_page.hpp"
#include "html/write_report.hpp"
#include "reports/html/report_test_support.hpp"

namespace fallrecon::reports {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace fallrecon::reports::testing;

double value_of(const std::string& html, const std::string& name) { return json::parse(data_value(html, name)).get<double>(); }

TEST(Report, SimulationFolderNumbersEqualResultJson) {
    const fs::path dir = fresh_dir("simulate");
    make_simulate_folder(dir);
    const ReportFiles files = write_report(dir);
    ASSERT_TRUE(fs::exists(dir / "report.html"));
    const std::string html = read_text(files.report);
    const json result = read_json(dir / "result.json");
    EXPECT_EQ(value_of(html, "hic15"), result["hic15"].get<double>());
    EXPECT_EQ(value_of(html, "head_peak_force_N"), result["head_peak_force_N"].get<double>());
    EXPECT_EQ(value_of(html, "end_time_s"), result["end_time_s"].get<double>());
    ASSERT_FALSE(result["contacts"].empty()) << "a floor drop touches the floor";
    EXPECT_EQ(value_of(html, "peak_force_N:1"), result["contacts"][0]["peak_force_N"].get<double>());
    EXPECT_EQ(value_of(html, "t_first_s:1"), result["contacts"][0]["t_first_s"].get<double>());
    // Figures per section: two posture views with 15 ellipses per posture
    // layer, the snapshot strip, the time histories and the head plots.
    EXPECT_EQ(count_in_section(html, "postures", "<svg"), 2);
    EXPECT_EQ(count_in_section(html, "postures", "data-segment="), 2 * 2 * 15);
    EXPECT_EQ(count_in_section(html, "fall", "<svg"), 6 + 3);
    EXPECT_EQ(count_in_section(html, "fall", "<canvas"), 1);
    EXPECT_EQ(count_in_section(html, "contacts", "<svg"), 2);
    EXPECT_EQ(count_in_section(html, "search", "<svg"), -1);  // no such section for a single run
    EXPECT_NE(html.find("not recorded by fallrecon simulate"), std::string::npos);
    // Self-contained: nothing loaded from elsewhere.
    EXPECT_EQ(html.find(" src="), std::string::npos);
    EXPECT_EQ(html.find("href=\"http"), std::string::npos);
    EXPECT_EQ(html.find("<link"), std::string::npos);
    EXPECT_NE(html.find(data_value(html, "end_time_s")), std::string::npos);
    EXPECT_TRUE(fs::exists(dir / "fall.gltf"));
}

TEST(Report, ReconstructionNumbersEqualReconstructionJson) {
    const fs::path dir = fresh_dir("reconstruct");
    make_reconstruct_folder(dir);
    const std::string html = read_text(write_report(dir).report);
    const json r = read_json(dir / "reconstruction.json");
    EXPECT_EQ(value_of(html, "best_objective_m"), r["best"]["objective_m"].get<double>());
    for (const auto& [name, value] : r["best"]["unknowns"].items()) {
        EXPECT_EQ(value_of(html, "unknown:" + name), value.get<double>()) << name;
        EXPECT_EQ(value_of(html, "consistent_min:" + name), r["consistent_set"]["unknowns"][name]["min"].get<double>());
        EXPECT_EQ(value_of(html, "consistent_max:" + name), r["consistent_set"]["unknowns"][name]["max"].get<double>());
    }
    for (const auto& [name, value] : r["best"]["per_segment_m"].items())
        EXPECT_EQ(value_of(html, "per_segment:" + name), value.get<double>()) << name;
    for (const json& h : r["hypotheses"]) {
        EXPECT_EQ(value_of(html, "hypothesis:" + h["name"].get<std::string>()), h["best_objective_m"].get<double>());
        EXPECT_EQ(data_value(html, "supported:" + h["name"].get<std::string>()), h["supported"].get<bool>() ? "true" : "false");
    }
    EXPECT_EQ(value_of(html, "wall_time_s"), 12.5);
    // Search figures: 2 main-effect plots, histogram, objective map, NLopt trace.
    EXPECT_EQ(count_in_section(html, "search", "<svg"), 5);
    EXPECT_EQ(count_in_section(html, "search", "class=\"cell\""), 9);
    EXPECT_EQ(count_in_section(html, "postures", "class=\"distance\""), 2 * 3);
    EXPECT_EQ(count_in_section(html, "postures", "class=\"found-point\""), 2 * 3);
    // Every trial CSV line: header + 9 trials (the torn line ignored).
    const std::string csv = read_text(dir / "trials.csv");
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 10);
    EXPECT_EQ(csv.substr(0, csv.find('\n')), "stage,trial,status,objective_m,heading_deg,push_speed");
    EXPECT_TRUE(fs::exists(dir / "best_trajectory.csv"));
}

TEST(Report, StairwellReconstructionReportEqualsReconstructionJson) {
    // The report `fallrecon reconstruct` wrote itself, on a real search.
    const fs::path dir = stairwell_reconstruct_folder();
    const std::string html = read_text(dir / "report.html");
    const json r = read_json(dir / "reconstruction.json");
    ASSERT_TRUE(r["best"].is_object());
    EXPECT_EQ(value_of(html, "best_objective_m"), r["best"]["objective_m"].get<double>());
    ASSERT_EQ(r["best"]["unknowns"].size(), 5u);
    for (const auto& [name, value] : r["best"]["unknowns"].items())
        EXPECT_EQ(value_of(html, "unknown:" + name), value.get<double>()) << name;
    ASSERT_EQ(r["best"]["per_segment_m"].size(), 3u);  // OBJ2: head and the two upper legs
    for (const auto& [name, value] : r["best"]["per_segment_m"].items())
        EXPECT_EQ(value_of(html, "per_segment:" + name), value.get<double>()) << name;
    ASSERT_EQ(r["hypotheses"].size(), 2u);
    for (const json& h : r["hypotheses"]) {
        const std::string name = h["name"].get<std::string>();
        EXPECT_EQ(data_value(html, "supported:" + name), h["supported"].get<bool>() ? "true" : "false");
        EXPECT_EQ(data_value(html, "robust:" + name), h["verdict_robust"].get<bool>() ? "true" : "false");
    }
    // The best fit simulated again at half the step, twice the iterations,
    // with resolved contacts, with one contact point per pair, with the
    // hard stops as rigid limits, with midpoint steps and with its unknowns
    // nudged, as reconstruct measured it.
    ASSERT_EQ(r["best"]["numerical_checks"].size(), 10u);
    EXPECT_EQ(r["best"]["numerical_checks"][2]["variant"], "resolved contacts");
    EXPECT_EQ(r["best"]["numerical_checks"][3]["variant"], "one contact point per pair");
    EXPECT_EQ(r["best"]["numerical_checks"][4]["variant"], "the hard stops as rigid limits");
    EXPECT_EQ(r["best"]["numerical_checks"][5]["variant"], "midpoint steps");
    EXPECT_EQ(r["best"]["numerical_checks"][6]["variant"], "nudged unknowns 1");
    EXPECT_EQ(r["best"]["numerical_checks"][9]["variant"], "nudged unknowns 4");
    // The switch reads as a switch.
    EXPECT_NE(html.find("data-name=\"check_value:one contact point per pair\" data-value=\"1.0\">true</td>"),
              std::string::npos);
    EXPECT_NE(html.find("data-name=\"check_value:the hard stops as rigid limits\" data-value=\"1.0\">true</td>"),
              std::string::npos);
    EXPECT_NE(html.find("data-name=\"check_value:midpoint steps\" data-value=\"1.0\">midpoint</td>"), std::string::npos);
    for (const json& c : r["best"]["numerical_checks"]) {
        const std::string variant = c["variant"].get<std::string>();
        EXPECT_EQ(value_of(html, "check_value:" + variant), c["value"].get<double>());
        if (c["objective_m"].is_number())
            EXPECT_EQ(value_of(html, "check_objective:" + variant), c["objective_m"].get<double>()) << variant;
    }
    EXPECT_TRUE(fs::exists(dir / "best" / "result.json"));
    EXPECT_TRUE(fs::exists(dir / "fall.gltf"));
    // One main-effect plot per unknown, the histogram, the map, the trace.
    EXPECT_EQ(count_in_section(html, "search", "<svg"), 5 + 3);
    // The screen's caption gives both numbers the drop rule reads, the
    // full factorial's elementary effect among them.
    for (const json& e : r["stages"][0]["main_effects"]) {
        ASSERT_TRUE(e["relative_elementary_effect"].is_number()) << e["name"];
        EXPECT_NE(html.find(e["name"].get<std::string>() + " " + shown(100.0 * e["relative_range"].get<double>(), 1) +
                            " % (elementary " + shown(100.0 * e["relative_elementary_effect"].get<double>(), 1) + " %)"),
                  std::string::npos)
            << e["name"];
    }
    // Every found segment in both views.
    const json c = read_json(dir / "case.json");
    const int found = static_cast<int>(c["evidence"]["found_posture"].size());
    EXPECT_EQ(found, 15);
    EXPECT_EQ(count_in_section(html, "postures", "class=\"found-point\""), 2 * found);
    EXPECT_EQ(count_in_section(html, "postures", "class=\"distance\""), 2 * found);
}

TEST(Report, ReconstructionWithoutBestRunSaysSo) {
    const fs::path dir = fresh_dir("reconstruct-no-run");
    make_reconstruct_folder(dir);
    fs::remove_all(dir / "best");
    const std::string html = read_text(write_report(dir).report);
    EXPECT_GE(count_in_section(html, "postures", "Not available"), 1);
    EXPECT_GE(count_in_section(html, "fall", "Not available"), 1);
    EXPECT_GE(count_in_section(html, "contacts", "Not available"), 1);
    EXPECT_FALSE(fs::exists(dir / "fall.gltf"));
}

// Corrupts a fresh simulate folder and expects an InputError naming the file,
// with no report written.
void expect_rejected(const std::string& name, const std::function<void(const fs::path&)>& corrupt,
                     const std::string& file, const std::string& words) {
    const fs::path dir = fresh_dir("bad-" + name);
    make_simulate_folder(dir);
    corrupt(dir);
    try {
        write_report(dir);
        ADD_FAILURE() << name << ": no error";
    } catch (const InputError& e) {
        EXPECT_NE(e.file().find(file), std::string::npos) << name << ": " << e.what();
        EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << name << ": " << e.what();
    }
    EXPECT_FALSE(fs::exists(dir / "report.html")) << name;
    EXPECT_FALSE(fs::exists(dir / "fall.gltf")) << name;
}

void write(const fs::path& f, const std::string& text) { std::ofstream(f, std::ios::binary | std::ios::trunc) << text; }

TEST(Report, CorruptedOrOldFoldersGiveClearErrors) {
    expect_rejected("missing-result", [](const fs::path& d) { fs::remove(d / "result.json"); }, "result.json", "reconstruction.json");
    expect_rejected("malformed-json", [](const fs::path& d) { write(d / "result.json", "{\"status\": "); }, "result.json", "not valid JSON");
    expect_rejected("old-version", [](const fs::path& d) {
        json j = read_json(d / "result.json");
        j["fallrecon_version"] = "0.0.1-old";
        j["fallrecon_version"] = "7.2.0";
        write(d / "result.json", j.dump());
    }, "result.json", "written by 7.2.0");
    expect_rejected("no-version", [](const fs::path& d) {
        json j = read_json(d / "result.json");
        j.erase("fallrecon_version");
        write(d / "result.json", j.dump());
    }, "result.json", "/fallrecon_version");
    expect_rejected("missing-segment", [](const fs::path& d) {
        json j = read_json(d / "result.json");
        j["segments"].erase("head");
        write(d / "result.json", j.dump());
    }, "result.json", "/segments/head");
    expect_rejected("truncated-csv", [](const fs::path& d) {
        std::string csv = read_text(d / "trajectory.csv");
        write(d / "trajectory.csv", csv.substr(0, csv.size() - 40));
    }, "trajectory.csv", "truncated");
    expect_rejected("missing-csv", [](const fs::path& d) { fs::remove(d / "trajectory.csv"); }, "trajectory.csv", "missing");
    const fs::path bad = fresh_dir("bad-reconstruction");
    write(bad / "reconstruction.json", "[1, 2]");
    EXPECT_THROW(write_report(bad), InputError);
    EXPECT_FALSE(fs::exists(bad / "report.html"));
}

}  // namespace
}  // namespace fallrecon::reports
