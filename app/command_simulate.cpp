// fallrecon simulate: one fall from a case, written to DIR/result.json and
// DIR/trajectory.csv, with a short summary on stdout.

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "fallrecon/effects.hpp"
#include "fallrecon/simulation.hpp"
#include "io/atomic_file.hpp"
#include "scene/case_body.hpp"
#include "scene/case_json.hpp"
#include "simulation_folder.hpp"
#include "simulation_nudge.hpp"
#include "text/text_table.hpp"

namespace fallrecon::app {
namespace {

struct SimulateOptions {
    std::string case_file;
    std::vector<std::string> overrides;
    std::string out;
    int nudges = 0;
    bool quiet = false;
};

void print_nudge_summary(const NudgeSpread& spread, const std::filesystem::path& file) {
    using reports::fixed;
    // The segment that moved most; NaN (no valid nudged run) never wins.
    std::size_t worst = spread.max_distance_m.size();
    for (std::size_t s = 0; s < spread.max_distance_m.size(); ++s)
        if (!std::isnan(spread.max_distance_m[s]) &&
            (worst == spread.max_distance_m.size() || spread.max_distance_m[s] > spread.max_distance_m[worst]))
            worst = s;
    std::cout << "nudged " << spread.runs.size() << " times (x, y by 1 nm, heading by 1e-9 rad): ";
    if (worst == spread.max_distance_m.size()) {
        std::cout << "no nudged run ended valid; wrote " << file.string() << "\n";
        return;
    }
    std::cout << "final centres of mass move by up to " << fixed(spread.max_distance_m[worst], 3) << " m ("
              << spread.segments[worst] << ")";
    for (std::size_t s = 0; s < spread.segments.size(); ++s)
        if (spread.segments[s] == "head") std::cout << ", head " << fixed(spread.max_distance_m[s], 3) << " m";
    std::cout << "; wrote " << file.string() << "\n";
}

void print_summary(const SimulationResult& result, const std::filesystem::path& out) {
    using reports::fixed;
    std::cout << "status: " << to_string(result.status) << " (" << result.status_reason << ") at t = "
              << fixed(result.end_time_s, 3) << " s\n"
              << "head peak contact force: " << fixed(result.head_peak_force_N / 1000.0, 2)
              << " kN, HIC15: " << fixed(result.hic15, 0) << "\n";
    reports::TextTable sequence({"#", "segment", "hit", "t_first_s", "peak_force_N", "impulse_Ns"});
    const std::size_t shown = std::min<std::size_t>(result.contacts.size(), 10);
    for (std::size_t i = 0; i < shown; ++i) {
        const ContactEvent& event = result.contacts[i];
        sequence.add_row({std::to_string(i + 1), event.segment, event.other, fixed(event.t_first_s, 3),
                          fixed(event.peak_force_N, 0), fixed(event.impulse_N_s, 1)});
    }
    std::cout << "impact sequence (first " << shown << " of " << result.contacts.size() << "):\n"
              << sequence.render() << "wrote " << (out / "result.json").string() << " and "
              << (out / "trajectory.csv").string() << "\n";
}

int run_simulate(const SimulateOptions& options) {
    const Case c = load_case(options.case_file, options.overrides);
    const CaseTrial trial = case_trial(c);
    const SimulationResult result = simulate(trial.body, trial.scene, trial.initial, trial.settings);

    const std::filesystem::path out(options.out);
    write_simulation_folder(out, result, trial.body, c.effective_json, options.case_file);
    const std::filesystem::path report = write_report_for(out, "");
    if (!options.quiet) {
        print_summary(result, out);
        std::cout << "report: " << report.string() << "\n";
    }
    if (options.nudges > 0) {
        const NudgeSpread spread = nudge_spread(trial, result, options.nudges);
        write_file_atomically(out / "nudge.json", nudge_spread_to_json(spread).dump(2) + "\n");
        if (!options.quiet) print_nudge_summary(spread, out / "nudge.json");
    }
    // An unstable trial is a result, not a crash; the status says so.
    return 0;
}

}  // namespace

Runner register_simulate_command(CLI::App& app) {
    auto options = std::make_shared<SimulateOptions>();
    CLI::App* command = app.add_subcommand(
        "simulate", "Simulate one fall from a case file until the body comes to rest; write DIR/result.json "
                    "(final pose, contacts, head force, HIC15, energy, settings) and DIR/trajectory.csv.");
    command->add_option("case", options->case_file, "Case JSON")->required()->check(CLI::ExistingFile);
    command->add_option("--set", options->overrides,
                        "Override a case value, e.g. --set initial.push.speed=2.5 (repeatable)");
    command->add_option("--out", options->out, "Output directory")->required();
    command->add_option("--nudge", options->nudges,
                        "Also simulate the fall K more times with x, y moved by 1 nm and the heading by 1e-9 rad, "
                        "and write how far each segment's end moves to DIR/nudge.json (default 0: off)")
        ->check(CLI::NonNegativeNumber);
    command->add_flag("--quiet,-q", options->quiet, "Print no summary");
    return [options] { return run_simulate(*options); };
}

}  // namespace fallrecon::app
