// fallrecon bench speed | convergence | sweep (app/bench_sweep.cpp)
//
// speed: wall and CPU time per trial of the benchmark fall on one thread, with
// everything on, self-collision off and hard stops off (issue 3, "Speed").
// convergence: a full factorial over the case's unknowns, each trial run at
// (h, N), (h/2, N) and (h, 2N) (the h/2 run with the case's
// contact_resolution halved too, when it sets one), and once more at (h, N) with every unknown
// nudged by one part in 1e9 of its range; per trial the OBJ2 distance between
// the final poses of two runs (summed horizontal COM distance of head and both
// upper legs), its median and 90th percentile, and how many trials change
// status (issue 3, "Convergence"). The nudged run measures the model's own
// determinacy: a change far below any physical uncertainty, so whatever it
// moves the final pose by is the floor under which no step or iteration
// comparison can converge. JSON on stdout (and --out), a summary on stderr.

#include "command_bench.hpp"
#include "bench_output.hpp"
#include "bench_sweep.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "fallrecon/effects.hpp"
#include "fallrecon/error.hpp"
#include "fallrecon/simulation.hpp"
#include "fallrecon/version.hpp"
#include "scene/case_body.hpp"
#include "scene/case_json.hpp"
#include "scene/overrides.hpp"
#include "search/designs.hpp"
#include "search/reconstruct/numerical_check.hpp"

namespace fallrecon::app {
namespace {

// OBJ2 of seed 003: head and both upper legs.
const std::vector<std::string> kObj2Segments = {"head", "right_upper_leg", "left_upper_leg"};

struct CommonOptions {
    std::string case_file;
    std::vector<std::string> overrides;
    double step_s = 0.0;     // 0: the case's
    int iterations = 0;      // 0: the case's
    double max_time_s = 0.0; // 0: the case's
    std::string out;
    bool quiet = false;
};

struct ConvergenceOptions {
    CommonOptions common;
    int threads = 0;
    int levels = 0;  // 0: each unknown's own
};

struct SpeedOptions {
    CommonOptions common;
    int trials = 7;
};

std::string first_existing(const std::vector<std::string>& candidates) {
    for (const std::string& c : candidates)
        if (std::filesystem::exists(c)) return c;
    throw InputError(candidates.front(), "", "an existing case file (pass --case FILE)");
}

// The case JSON with --set, --step, --iterations and --max-time applied.
nlohmann::json base_case_json(const CommonOptions& options) {
    nlohmann::json json = read_case_file_json(options.case_file);
    apply_overrides(json, options.overrides);
    if (options.step_s > 0.0) set_case_value(json, "simulation.step_s", options.step_s, "--step");
    if (options.iterations > 0) set_case_value(json, "simulation.solver_iterations", options.iterations, "--iterations");
    if (options.max_time_s > 0.0) set_case_value(json, "simulation.max_time_s", options.max_time_s, "--max-time");
    return json;
}

double thread_cpu_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double quantile(std::vector<double> values, double p) {
    // Linear interpolation between order statistics (R type 7).
    if (values.empty()) return std::nan("");
    std::sort(values.begin(), values.end());
    const double pos = p * static_cast<double>(values.size() - 1);
    const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
    const std::size_t hi = std::min(lo + 1, values.size() - 1);
    return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

void emit(const nlohmann::json& record, const CommonOptions& options) { emit_bench_json(record, options.out); }

// ---------------------------------------------------------------- speed ----

int run_speed(SpeedOptions options) {
    if (options.common.case_file.empty())
        options.common.case_file = first_existing({"cases/examples/stairwell_fall.json"});
    if (options.trials < 1) throw InputError("--trials", "--trials", "at least 1 trial");
    const nlohmann::json json = base_case_json(options.common);
    const Case c = case_from_json(json, options.common.case_file);
    const CaseTrial trial = case_trial(c);

    struct Variant {
        const char* name;
        bool self_collision;
        bool joint_limits;
    };
    const Variant variants[] = {{"all_on", true, true}, {"self_collision_off", false, true}, {"hard_stops_off", true, false}};
    nlohmann::json out = nlohmann::json::object();
    out["format"] = "fallrecon-bench-speed";
    out["fallrecon_version"] = kVersion;
    out["case_file"] = options.common.case_file;
    out["step_s"] = c.settings.step_s;
    out["solver_iterations"] = c.settings.solver_iterations;
    out["trials"] = options.trials;
    out["threads"] = 1;
    // Warm-up before anything is timed: on the machines measured the first
    // trials of a run were 20-35 % slower for about 0.2 s (the core clocking
    // up), which a median over 11 trials of the first variant did not
    // always leave behind. Half a second of unmeasured trials, then one more
    // per variant (a thread's first world costs more).
    int warmup_trials = 0;
    for (const auto warm_start = std::chrono::steady_clock::now();
         warmup_trials < 3 || std::chrono::steady_clock::now() - warm_start < std::chrono::milliseconds(500);
         ++warmup_trials)
        simulate(trial.body, trial.scene, trial.initial, c.settings);
    out["warmup_trials"] = warmup_trials;
    nlohmann::json list = nlohmann::json::array();
    for (const Variant& v : variants) {
        SimulationSettings settings = c.settings;
        settings.self_collision = settings.self_collision && v.self_collision;
        settings.joint_limits = settings.joint_limits && v.joint_limits;
        simulate(trial.body, trial.scene, trial.initial, settings);
        std::vector<double> wall_ms, cpu_ms;
        SimulationResult result;
        for (int t = 0; t < options.trials; ++t) {
            const auto start = std::chrono::steady_clock::now();
            const double cpu0 = thread_cpu_seconds();
            result = simulate(trial.body, trial.scene, trial.initial, settings);
            cpu_ms.push_back(1e3 * (thread_cpu_seconds() - cpu0));
            wall_ms.push_back(1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
        }
        const auto substepped = result.settings.find("engine.substepped_base_steps");
        nlohmann::json item = {{"variant", v.name},
                               {"self_collision", settings.self_collision},
                               {"joint_limits", settings.joint_limits},
                               {"median_wall_ms", quantile(wall_ms, 0.5)},
                               {"median_cpu_ms", quantile(cpu_ms, 0.5)},
                               {"min_wall_ms", *std::min_element(wall_ms.begin(), wall_ms.end())},
                               {"wall_ms", wall_ms},
                               {"steps", result.steps},
                               // Once the step must be small enough to converge, this is the
                               // measure: a trial costs it times the steps its step size needs.
                               {"median_wall_us_per_step",
                                result.steps > 0 ? 1e3 * quantile(wall_ms, 0.5) / static_cast<double>(result.steps) : 0.0},
                               {"substepped_base_steps", substepped == result.settings.end() ? 0.0 : substepped->second},
                               {"status", to_string(result.status)},
                               {"status_reason", result.status_reason},
                               {"end_time_s", result.end_time_s}};
        if (!options.common.quiet)
            std::cerr << v.name << ": median " << item["median_wall_ms"].get<double>() << " ms wall, "
                      << item["median_cpu_ms"].get<double>() << " ms CPU, " << result.steps << " steps ("
                      << item["median_wall_us_per_step"].get<double>() << " us each), "
                      << result.status_reason << " at " << result.end_time_s << " s\n";
        list.push_back(std::move(item));
    }
    out["variants"] = std::move(list);
    emit(out, options.common);
    return 0;
}

// ---------------------------------------------------------- convergence ----

// Seed 003 Table 5's unknowns on the example stairwell case, when the case
// names no unknowns of its own.
std::vector<search::Factor> fallback_factors() {
    return {{"x", "initial.x", 0.0, 1.0, 3},
            {"y", "initial.y", -0.25, 0.15, 3},
            {"theta", "initial.heading_deg", -90.0, 90.0, 3},
            {"v", "initial.push.speed", -10.0, -0.1, 3},
            {"omega", "initial.angular_velocity_deg_s.2", -10.0, 10.0, 3}};
}

std::vector<search::Factor> case_factors(const nlohmann::json& json, const std::string& file) {
    if (!json.contains("unknowns")) return fallback_factors();
    const nlohmann::json& unknowns = json.at("unknowns");
    if (!unknowns.is_array() || unknowns.empty()) throw InputError(file, "/unknowns", "a non-empty array of unknowns");
    std::vector<search::Factor> factors;
    for (std::size_t i = 0; i < unknowns.size(); ++i) {
        const nlohmann::json& u = unknowns[i];
        const std::string at = "/unknowns/" + std::to_string(i);
        try {
            factors.push_back({u.at("name").get<std::string>(), u.at("path").get<std::string>(), u.at("min").get<double>(),
                               u.at("max").get<double>(), u.value("levels", 3)});
        } catch (const nlohmann::json::exception&) {
            throw InputError(file, at, "an unknown with name, path, min, max (and optional levels)");
        }
    }
    return factors;
}

struct RunSetting {
    const char* name;
    double step_s;
    int iterations;
    double nudge = 0.0;  // every unknown moved by this fraction of its range (reconstruct's nudge size)
    // > 0: simulation.contact_resolution for this run. With a resolution set,
    // a loaded contact's substep is resolution / rate, not a fraction of h,
    // so halving the step must halve it too or the two runs would share
    // their effective step wherever a contact is loaded.
    double contact_resolution = 0.0;
};


struct RunOutcome {
    std::string status;
    double end_time_s = 0.0;
    long steps = 0;
    double wall_s = 0.0;
    std::vector<Vec3> obj2_com;  // final COMs of kObj2Segments
};

RunOutcome run_one(const nlohmann::json& base, const std::string& file, const BodyModel& body,
                   const std::vector<search::Factor>& factors, const search::TrialPoint& point,
                   const RunSetting& setting) {
    nlohmann::json json = base;
    for (const search::FactorValue& v : point.values) {
        double value = v.value;
        for (const search::Factor& f : factors)
            if (f.path == v.path) value += setting.nudge * (f.max - f.min);
        set_case_value(json, v.path, value, "unknowns");
    }
    set_case_value(json, "simulation.step_s", setting.step_s, "bench");
    set_case_value(json, "simulation.solver_iterations", setting.iterations, "bench");
    if (setting.contact_resolution > 0.0)
        set_case_value(json, "simulation.contact_resolution", setting.contact_resolution, "bench");
    const Case c = case_from_json(json, file);
    const CaseTrial trial = case_trial(c, body);
    const auto start = std::chrono::steady_clock::now();
    const SimulationResult result = simulate(trial.body, trial.scene, trial.initial, trial.settings);
    RunOutcome out;
    out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    out.status = to_string(result.status);
    out.end_time_s = result.end_time_s;
    out.steps = result.steps;
    for (const std::string& name : kObj2Segments) {
        const auto at = std::find(result.segment_names.begin(), result.segment_names.end(), name);
        if (at == result.segment_names.end()) throw InputError(file, "/body", "a body with segment '" + name + "' (OBJ2)");
        out.obj2_com.push_back(result.final_segments[at - result.segment_names.begin()].com_m);
    }
    return out;
}

double obj2_distance(const RunOutcome& a, const RunOutcome& b) {
    double sum = 0.0;
    for (std::size_t i = 0; i < a.obj2_com.size(); ++i) sum += (a.obj2_com[i] - b.obj2_com[i]).head<2>().norm();
    return sum;
}

nlohmann::json comparison(const std::vector<std::vector<RunOutcome>>& runs, int a, int b, const RunSetting* settings,
                          std::vector<double>& distances) {
    distances.clear();
    int status_differs = 0, non_finite = 0;
    for (const auto& trial : runs) {
        const double d = obj2_distance(trial[a], trial[b]);
        if (std::isfinite(d)) distances.push_back(d);
        else ++non_finite;
        if (trial[a].status != trial[b].status) ++status_differs;
    }
    return {{"between", {settings[a].name, settings[b].name}},
            {"median_m", quantile(distances, 0.5)},
            {"p90_m", quantile(distances, 0.9)},
            {"max_m", distances.empty() ? std::nan("") : *std::max_element(distances.begin(), distances.end())},
            // The 5 cm: with an odd number of trials the median is
            // within it exactly when at least half of them are, and this
            // count says by how much.
            {"within_5cm", std::count_if(distances.begin(), distances.end(), [](double d) { return d <= 0.05; })},
            {"trials", runs.size()},
            {"non_finite", non_finite},
            {"status_differs", status_differs}};
}

int run_convergence(ConvergenceOptions options) {
    CommonOptions& common = options.common;
    if (common.case_file.empty())
        common.case_file = first_existing({"cases/stairwell/stairwell.json", "cases/examples/stairwell_fall.json"});
    const nlohmann::json base = base_case_json(common);
    const Case base_case = case_from_json(base, common.case_file);
    const BodyModel body = build_case_body(base_case);
    std::vector<search::Factor> factors = case_factors(base, common.case_file);
    if (options.levels > 0)
        for (search::Factor& f : factors) f.levels = options.levels;
    const search::Design design = search::full_factorial(factors);

    const double h = base_case.settings.step_s;
    const int n = base_case.settings.solver_iterations;
    const double r = base_case.settings.contact_resolution;
    const RunSetting settings[] = {{"h_N", h, n},
                                   {"half_h_N", 0.5 * h, n, 0.0, 0.5 * r},
                                   {"h_2N", h, 2 * n},
                                   {"h_N_nudged", h, n, reconstruct::kNudgeFraction}};
    constexpr int kSettings = 4;
    const std::size_t trials = design.points.size();
    std::vector<std::vector<RunOutcome>> runs(trials, std::vector<RunOutcome>(kSettings));

    const int threads = options.threads > 0 ? options.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const auto started = std::chrono::steady_clock::now();
    tbb::task_arena arena(threads);
    arena.execute([&] {
        tbb::parallel_for(std::size_t{0}, trials * kSettings, [&](std::size_t job) {
            const std::size_t t = job / kSettings;
            const int s = static_cast<int>(job % kSettings);
            runs[t][s] = run_one(base, common.case_file, body, factors, design.points[t], settings[s]);
        });
    });
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

    nlohmann::json out = nlohmann::json::object();
    out["format"] = "fallrecon-bench-convergence";
    out["fallrecon_version"] = kVersion;
    out["case_file"] = common.case_file;
    out["step_s"] = h;
    out["solver_iterations"] = n;
    out["max_time_s"] = base_case.settings.max_time_s;
    out["threads"] = threads;
    out["wall_time_s"] = wall;
    out["objective"] = {{"name", "OBJ2"},
                        {"segments", kObj2Segments},
                        {"distance", "sum over the segments of the horizontal (x, y) distance between final COMs, m"}};
    nlohmann::json mapping = nlohmann::json::array();
    for (const search::Factor& f : factors)
        mapping.push_back({{"name", f.name}, {"path", f.path}, {"min", f.min}, {"max", f.max}, {"levels", f.levels}});
    out["unknowns"] = mapping;
    out["unknowns_source"] = base.contains("unknowns") ? "case unknowns" : "fallback mapping (seed 003 Table 5)";
    nlohmann::json setting_list = nlohmann::json::array();
    for (const RunSetting& s : settings)
        setting_list.push_back({{"name", s.name},
                                {"step_s", s.step_s},
                                {"solver_iterations", s.iterations},
                                {"contact_resolution", s.contact_resolution > 0.0 ? s.contact_resolution : r},
                                {"nudge_fraction_of_range", s.nudge}});
    out["settings"] = setting_list;
    std::vector<double> step_d, iter_d, nudge_d;
    out["step"] = comparison(runs, 0, 1, settings, step_d);
    out["iterations"] = comparison(runs, 0, 2, settings, iter_d);
    out["nudge"] = comparison(runs, 0, 3, settings, nudge_d);

    nlohmann::json trial_list = nlohmann::json::array();
    std::vector<double> cpu_per_setting(kSettings, 0.0);
    for (std::size_t t = 0; t < trials; ++t) {
        nlohmann::json values = nlohmann::json::object();
        for (const search::FactorValue& v : design.points[t].values) values[v.name] = v.value;
        nlohmann::json per_run = nlohmann::json::array();
        for (int s = 0; s < kSettings; ++s) {
            const RunOutcome& r = runs[t][s];
            cpu_per_setting[s] += r.wall_s;
            per_run.push_back({{"setting", settings[s].name}, {"status", r.status}, {"end_time_s", r.end_time_s},
                               {"steps", r.steps}, {"wall_s", r.wall_s}});
        }
        trial_list.push_back({{"trial", design.points[t].trial},
                              {"values", values},
                              {"step_distance_m", obj2_distance(runs[t][0], runs[t][1])},
                              {"iterations_distance_m", obj2_distance(runs[t][0], runs[t][2])},
                              {"nudge_distance_m", obj2_distance(runs[t][0], runs[t][3])},
                              {"runs", per_run}});
    }
    nlohmann::json mean_wall = nlohmann::json::object();
    for (int s = 0; s < kSettings; ++s) mean_wall[settings[s].name] = 1e3 * cpu_per_setting[s] / static_cast<double>(trials);
    out["mean_wall_ms_per_trial"] = mean_wall;
    out["trials"] = trial_list;
    if (!common.quiet) {
        auto line = [](const char* what, const nlohmann::json& c) {
            std::cerr << what << ": median " << c["median_m"].get<double>() << " m, P90 " << c["p90_m"].get<double>()
                      << " m, max " << c["max_m"].get<double>() << " m, " << c["within_5cm"].get<long>()
                      << " within 5 cm, status differs in " << c["status_differs"].get<int>() << " of "
                      << c["trials"].get<std::size_t>() << "\n";
        };
        std::cerr << "convergence over " << trials << " trials at h = " << h << " s, N = " << n << " (" << wall << " s)\n";
        line("h vs h/2", out["step"]);
        line("N vs 2N", out["iterations"]);
        line("nudged by 1e-9 of each range", out["nudge"]);
    }
    emit(out, common);
    return 0;
}

void add_common(CLI::App* command, CommonOptions& options) {
    command->add_option("--case", options.case_file, "Case JSON")->check(CLI::ExistingFile);
    command->add_option("--set", options.overrides, "Override a case value, e.g. --set simulation.step_s=0.002 (repeatable)");
    command->add_option("--step", options.step_s, "Base step h, s (default: the case's)")->check(CLI::PositiveNumber);
    command->add_option("--iterations", options.iterations, "Solver iterations N (default: the case's)")
        ->check(CLI::PositiveNumber);
    command->add_option("--max-time", options.max_time_s, "Simulated time limit per trial, s (default: the case's)")
        ->check(CLI::PositiveNumber);
    command->add_option("--out", options.out, "Also write the JSON to this file");
    command->add_flag("--quiet,-q", options.quiet, "No summary on stderr");
}

}  // namespace

Runner register_bench_command(CLI::App& app) {
    auto speed = std::make_shared<SpeedOptions>();
    auto convergence = std::make_shared<ConvergenceOptions>();
    CLI::App* command = app.add_subcommand("bench", "Engine benchmarks: one-core speed per trial, step/iteration "
                                                    "convergence over a screening design, and a whole sweep's wall time.");
    command->require_subcommand(1);
    CLI::App* speed_command = command->add_subcommand(
        "speed", "Median wall/CPU ms per trial on one thread (default case cases/examples/stairwell_fall.json): all "
                 "on, self-collision off, hard stops off.");
    add_common(speed_command, speed->common);
    speed_command->add_option("--trials", speed->trials, "Trials per variant (default 7)");
    CLI::App* convergence_command = command->add_subcommand(
        "convergence", "Full factorial over the case's unknowns (default cases/stairwell/stairwell.json) at (h, N), "
                       "(h/2, N) (and half the case's contact_resolution, if set), (h, 2N) and (h, N) with every unknown "
                       "nudged by 1e-9 of its range: OBJ2 distance median and P90, status changes.");
    add_common(convergence_command, convergence->common);
    convergence_command->add_option("--threads", convergence->threads, "Worker threads (default: all cores)");
    convergence_command->add_option("--levels", convergence->levels, "Levels per unknown (default: each unknown's)")
        ->check(CLI::Range(2, 9));
    auto sweep = std::make_shared<BenchSweepOptions>();
    CLI::App* sweep_command = add_bench_sweep_command(*command, *sweep);
    return [speed, convergence, sweep, speed_command, sweep_command] {
        if (speed_command->parsed()) return run_speed(*speed);
        if (sweep_command->parsed()) return run_bench_sweep(*sweep);
        return run_convergence(*convergence);
    };
}

}  // namespace fallrecon::app
