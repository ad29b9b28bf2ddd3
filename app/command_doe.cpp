// fallrecon doe: one design sweep over a case's unknowns (the case's first
// search stage, or --design), streamed to DIR/doe.jsonl (resumable) and
// summarised with main effects in DIR/doe.json.

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "interrupt.hpp"
#include "search_run_options.hpp"
#include "fallrecon/error.hpp"
#include "fallrecon/version.hpp"
#include "io/atomic_file.hpp"
#include "search/designs.hpp"
#include "search/progress_bar.hpp"
#include "search/reconstruct/output_dir.hpp"
#include "search/reconstruct/prepared_case.hpp"
#include "search/reconstruct/reconstruction_json.hpp"
#include "search/run_trials.hpp"
#include "search/screening.hpp"

namespace fallrecon::app {
namespace {

struct DoeOptions : SearchRunOptions {
    std::string design;  // "" = the case's first stage
    int levels = 0;      // 0 = the stage's (or the unknowns') levels
    int samples = 0;
    std::uint64_t seed = 0;
};

// The sweep: --design if given, else the case's first stage, else (no
// search section) a full factorial with each unknown's own levels.
search::Design sweep_design(const reconstruct::PreparedCase& prepared, const DoeOptions& options) {
    const search::SearchPlan& plan = prepared.spec.plan;
    std::vector<search::Factor> factors = plan.factors;
    search::StageSpec stage = plan.stages.front();
    bool own_levels = !prepared.spec.has_search_section;
    if (!options.design.empty()) {
        stage.design = search::parse_design_kind(options.design, "--design", "--design");
        stage.samples = options.samples;
        stage.seed = options.seed;
        own_levels = true;
    }
    if (options.levels > 0) {
        stage.levels = options.levels;
        own_levels = false;
    }
    if (!own_levels)
        for (search::Factor& f : factors) f.levels = stage.levels;
    // An unknown pinned to one value (min == max, e.g. by --set) is held, not varied.
    std::vector<search::FixedFactor> fixed = plan.fixed;
    std::erase_if(factors, [&](const search::Factor& f) {
        if (f.min != f.max) return false;
        fixed.push_back({f.name, f.path, f.min});
        return true;
    });
    switch (stage.design) {
        case search::DesignKind::full_factorial: return search::with_fixed(search::full_factorial(factors), fixed);
        case search::DesignKind::latin_hypercube:
        case search::DesignKind::sobol:
            if (stage.samples < 1) throw InputError("--samples", "--samples", "a sample count >= 1 for an LHS or Sobol design");
            return search::with_fixed(stage.design == search::DesignKind::sobol
                                          ? search::sobol(factors, stage.samples)
                                          : search::latin_hypercube(factors, stage.samples, stage.seed),
                                      fixed);
    }
    throw std::logic_error("unknown design kind");
}

int run_doe(const DoeOptions& options, const std::vector<std::string>& command_line) {
    using namespace fallrecon::reconstruct;
    const auto started = std::chrono::steady_clock::now();
    const PreparedCase prepared = prepare_case(options.case_file, options.overrides);
    const search::Design design = sweep_design(prepared, options);
    const std::filesystem::path out(options.out);
    claim_output_dir(out, prepared.c.effective_json, options.resume);

    const int threads = options.threads > 0 ? options.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    search::RunOptions run{threads, (out / "doe.jsonl").string(), options.resume, search::kDefaultPenalty,
                           search::make_stderr_progress(options.quiet), nullptr};
    install_interrupt_handler();
    const search::TrialEvaluator evaluator =
        interruptible(evaluator_factory(prepared, engine_simulate())(nlohmann::json::object()));
    search::RunResult result = search::run_trials(design, evaluator, run);

    search::StageSummary stage;
    stage.name = "doe";
    stage.design = design;
    stage.results_file = run.results_path;
    stage.evaluated = result.evaluated;
    stage.resumed = result.resumed;
    stage.records = result.records;
    stage.screening = search::main_effects(design, result.records);
    if (const search::TrialRecord* best = search::best_record(result.records)) stage.best = *best;
    stage.next_factors = design.factors;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

    nlohmann::json record = {{"format", "fallrecon-doe"}, {"version", 1}, {"fallrecon_version", kVersion},
                             {"case_file", options.case_file}, {"command_line", command_line},
                             {"stage", stage_to_json(stage)}, {"evaluations", result.evaluated},
                             {"resumed", result.resumed}, {"wall_time_s", wall}, {"threads", threads}};
    int valid = 0, time_limit = 0, unstable = 0, failed = 0;
    for (const search::TrialRecord& r : result.records) {
        if (r.outcome.status == "ok") ++valid;
        else if (r.outcome.status == "time_limit") ++time_limit;
        else if (r.outcome.status == "unstable") ++unstable;
        else ++failed;
    }
    record["status_counts"] = {{"ok", valid}, {"time_limit", time_limit}, {"unstable", unstable}, {"failed", failed}};
    if (stage.best) {
        nlohmann::json per_segment = stage.best->outcome.per_segment;
        record["best"] = {{"trial", stage.best->point.trial}, {"unknowns", stage_to_json(stage)["best"]["unknowns"]},
                          {"objective_m", stage.best->outcome.objective}, {"per_segment_m", per_segment}};
    } else {
        record["best"] = nullptr;
    }
    record["case"] = prepared.c.effective_json;
    write_file_atomically(out / "doe.json", record.dump(2) + "\n");

    if (!options.quiet) {
        std::cout << search::to_string(design.kind) << " sweep: " << design.points.size() << " trials (" << result.evaluated
                  << " run, " << result.resumed << " read back), " << valid << " ok, " << time_limit << " time_limit, "
                  << unstable << " unstable, " << failed << " failed; " << wall << " s on " << threads << " threads\n";
        if (stage.best) {
            std::cout << "best trial " << stage.best->point.trial << ": objective " << stage.best->outcome.objective << "\n";
            for (const search::FactorValue& v : stage.best->point.values) std::cout << "  " << v.name << " = " << v.value << "\n";
        }
        std::cout << "main effects (relative range; relative elementary effect):";
        for (const search::MainEffect& e : stage.screening->effects) {
            std::cout << " " << e.name << " " << 100.0 * e.relative_range << "%";
            if (std::isfinite(e.relative_elementary_effect)) std::cout << "; " << 100.0 * e.relative_elementary_effect << "%";
        }
        std::cout << "\nwrote " << (out / "doe.json").string() << " and " << run.results_path << "\n";
    }
    return 0;
}

}  // namespace

Runner register_doe_command(CLI::App& app) {
    auto options = std::make_shared<DoeOptions>();
    CLI::App* command = app.add_subcommand(
        "doe", "Run one design sweep over a case's unknowns (its first search stage, or --design): every trial "
               "streamed to DIR/doe.jsonl (resumable), main effects and the best trial in DIR/doe.json.");
    add_search_run_options(command, *options, "Case JSON with evidence, unknowns, objective", "sweep");
    command->add_option("--design", options->design, "full_factorial, lhs or sobol (default: the case's first stage)");
    command->add_option("--levels", options->levels, "Levels of every unknown (full factorial) or screening bins")
        ->check(CLI::PositiveNumber);
    command->add_option("--samples", options->samples, "Points of an LHS or Sobol design")->check(CLI::PositiveNumber);
    command->add_option("--seed", options->seed, "LHS seed");
    return [options] {
        std::vector<std::string> extra;
        if (!options->design.empty()) extra.insert(extra.end(), {"--design", options->design});
        if (options->levels > 0) extra.insert(extra.end(), {"--levels", std::to_string(options->levels)});
        if (options->samples > 0) extra.insert(extra.end(), {"--samples", std::to_string(options->samples)});
        if (options->seed > 0) extra.insert(extra.end(), {"--seed", std::to_string(options->seed)});
        return run_doe(*options, reconstruct::command_line("doe", options->case_file, options->out, options->threads,
                                                           options->resume, options->quiet, options->overrides, extra));
    };
}

}  // namespace fallrecon::app
