#include "bench_sweep.hpp"
#include "bench_output.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <thread>

#include <nlohmann/json.hpp>

#include "fallrecon/error.hpp"
#include "fallrecon/version.hpp"
#include "search/designs.hpp"
#include "search/progress_bar.hpp"
#include "search/reconstruct/prepared_case.hpp"
#include "search/run_trials.hpp"

namespace fallrecon::app {
namespace {

// The full factorial the bench times: every unknown at `levels` levels,
// the held ones (and any pinned by --set, min == max) at one value.
search::Design sweep_design(const reconstruct::PreparedCase& prepared, const BenchSweepOptions& options) {
    std::vector<search::Factor> factors = prepared.spec.plan.factors;
    std::vector<search::FixedFactor> fixed = prepared.spec.plan.fixed;
    for (const std::string& name : options.hold) {
        auto f = std::find_if(factors.begin(), factors.end(), [&](const search::Factor& x) { return x.name == name; });
        if (f == factors.end())
            throw InputError("--hold", "--hold", "the name of one of the case's unknowns, got \"" + name + "\"");
        f->min = f->max = 0.5 * (f->min + f->max);
    }
    std::erase_if(factors, [&](const search::Factor& f) {
        if (f.min != f.max) return false;
        fixed.push_back({f.name, f.path, f.min});
        return true;
    });
    for (search::Factor& f : factors) f.levels = options.levels;
    return search::with_fixed(search::full_factorial(factors), fixed);
}

double median(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    const std::size_t n = values.size();
    return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// Equal to the last bit, a NaN equal to a NaN (an unstable trial's).
bool same_number(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

// Statuses, objectives and per-segment distances equal, trial by trial.
bool same_trials(const search::RunResult& a, const search::RunResult& b) {
    if (a.records.size() != b.records.size()) return false;
    for (std::size_t i = 0; i < a.records.size(); ++i) {
        const search::TrialOutcome& x = a.records[i].outcome;
        const search::TrialOutcome& y = b.records[i].outcome;
        if (x.status != y.status || !same_number(x.objective, y.objective)) return false;
        if (x.per_segment.size() != y.per_segment.size()) return false;
        for (auto p = x.per_segment.begin(), q = y.per_segment.begin(); p != x.per_segment.end(); ++p, ++q)
            if (p->first != q->first || !same_number(p->second, q->second)) return false;
    }
    return true;
}

}  // namespace

CLI::App* add_bench_sweep_command(CLI::App& bench, BenchSweepOptions& options) {
    CLI::App* command = bench.add_subcommand(
        "sweep", "Wall time of a full-factorial sweep over the case's unknowns (default cases/stairwell/stairwell.json, "
                 "5 levels; the 625-run sweep: --hold omega) on one thread and on all cores, alternating: medians, "
                 "parallel speed-up, and whether every run gave the same trials.");
    command->add_option("--case", options.case_file, "Case JSON with unknowns, evidence and objective")
        ->check(CLI::ExistingFile);
    command->add_option("--set", options.overrides, "Override a case value (repeatable)");
    command->add_option("--hold", options.hold, "An unknown held at its range's midpoint (repeatable)");
    command->add_option("--levels", options.levels, "Levels per unknown (default 5)")->check(CLI::Range(2, 9));
    command->add_option("--repeats", options.repeats, "Runs per thread count (default 3)")->check(CLI::PositiveNumber);
    command->add_option("--threads", options.threads, "Threads of the parallel runs (default: all cores)")
        ->check(CLI::PositiveNumber);
    command->add_option("--out", options.out, "Also write the JSON to this file");
    command->add_flag("--quiet,-q", options.quiet, "No summary on stderr");
    return command;
}

int run_bench_sweep(const BenchSweepOptions& options) {
    const std::string case_file = options.case_file.empty() ? "cases/stairwell/stairwell.json" : options.case_file;
    if (!std::filesystem::exists(case_file)) throw InputError(case_file, "", "an existing case file (pass --case FILE)");
    const reconstruct::PreparedCase prepared = reconstruct::prepare_case(case_file, options.overrides);
    if (prepared.spec.plan.factors.empty()) throw InputError(case_file, "/unknowns", "at least one unknown to sweep");
    const search::Design design = sweep_design(prepared, options);
    const search::TrialEvaluator evaluator =
        reconstruct::evaluator_factory(prepared, reconstruct::engine_simulate())(nlohmann::json::object());
    const int parallel = options.threads > 0 ? options.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

    // Alternating (parallel, one thread, parallel, ...) so that a drift of
    // the machine's speed falls on both alike. Results are kept in memory:
    // `fallrecon doe` streams the same trials to a file.
    std::vector<int> order;
    for (int r = 0; r < options.repeats; ++r) {
        order.push_back(parallel);
        if (parallel != 1) order.push_back(1);
    }
    nlohmann::json runs = nlohmann::json::array();
    std::map<int, std::vector<double>> walls;
    search::RunResult first;
    bool identical = true;
    for (std::size_t i = 0; i < order.size(); ++i) {
        search::RunOptions run;
        run.threads = order[i];
        run.resume = false;
        run.progress = search::make_stderr_progress(options.quiet);  // a bar on a terminal only
        const auto started = std::chrono::steady_clock::now();
        search::RunResult result = search::run_trials(design, evaluator, run);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        walls[order[i]].push_back(wall);
        runs.push_back({{"threads", order[i]}, {"wall_s", wall}});
        if (i == 0) first = std::move(result);
        else identical = identical && same_trials(first, result);
        if (!options.quiet)
            std::cerr << "run " << i + 1 << "/" << order.size() << ": " << design.points.size() << " trials on " << order[i]
                      << (order[i] == 1 ? " thread, " : " threads, ") << wall << " s\n";
    }

    nlohmann::json out = {{"format", "fallrecon-bench-sweep"}, {"fallrecon_version", kVersion},
                          {"case_file", case_file}, {"overrides", options.overrides}, {"levels", options.levels},
                          {"trials", design.points.size()}, {"repeats", options.repeats}, {"runs", runs},
                          {"bit_identical", identical}};
    nlohmann::json varied = nlohmann::json::array(), held = nlohmann::json::array();
    for (const search::Factor& f : design.factors) varied.push_back(f.name);
    for (const search::FixedFactor& f : design.fixed) held.push_back({{"name", f.name}, {"value", f.value}});
    out["varied"] = varied;
    out["held"] = held;
    nlohmann::json medians = nlohmann::json::object();
    for (const auto& [threads, w] : walls)
        medians[std::to_string(threads)] = {{"median_wall_s", median(w)},
                                            {"min_wall_s", *std::min_element(w.begin(), w.end())},
                                            {"max_wall_s", *std::max_element(w.begin(), w.end())}};
    out["by_threads"] = medians;
    out["speed_up"] = parallel != 1 ? median(walls[1]) / median(walls[parallel]) : 1.0;
    std::map<std::string, int> counts;
    for (const search::TrialRecord& r : first.records) ++counts[r.outcome.status];
    out["status_counts"] = counts;
    if (const search::TrialRecord* best = search::best_record(first.records)) out["best_objective_m"] = best->outcome.objective;

    emit_bench_json(out, options.out);
    if (!options.quiet) {
        std::cerr << design.points.size() << " trials: median " << median(walls[parallel]) << " s on " << parallel
                  << " threads";
        if (parallel != 1) std::cerr << ", " << median(walls[1]) << " s on 1 (speed-up " << out["speed_up"].get<double>() << ")";
        std::cerr << "; " << (identical ? "every run gave the same trials" : "RUNS DIFFER") << "\n";
    }
    return identical ? 0 : 1;
}

}  // namespace fallrecon::app
