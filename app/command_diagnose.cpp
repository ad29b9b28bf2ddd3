// fallrecon diagnose: what the simulation of a case gets wrong against
// measured data, and the cause (docs/diagnose.md): the baseline fit of the
// case's unknowns, candidate effects refitted on a training part of the
// data and scored on the held-out part, the cause named when its gain is
// significant. Writes DIR/diagnosis.json and DIR/extended_case.json.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "fallrecon/effects.hpp"
#include "fallrecon/error.hpp"
#include "io/atomic_file.hpp"
#include "io/measured_data_read.hpp"
#include "scene/case_json.hpp"
#include "html/sections_diagnosis.hpp"
#include "search/diagnose/diagnosis.hpp"

namespace fallrecon::app {
namespace {

struct DiagnoseCommandOptions {
    std::string case_file;
    std::vector<std::string> data;
    std::vector<std::string> overrides;
    std::string out;
    int threads = 0;
    bool quiet = false;
    std::string split = "channels";
    double alpha = 0.01;
    int max_effects = diagnose::DiagnoseOptions{}.max_effects;
    std::vector<std::string> types;
    std::vector<std::string> locations;
    std::vector<std::string> only;
    bool no_inverse_dynamics = false;
    bool wald_only = false;
    int evaluations_per_parameter = 10;
    int refit_top = diagnose::DiagnoseOptions{}.refit_top;
};

int run_diagnose(const DiagnoseCommandOptions& options) {
    if (!(options.alpha > 0.0 && options.alpha < 1.0)) throw InputError("--alpha", "", "a level in (0, 1)");
    if (options.max_effects < 1 || options.max_effects > 5) throw InputError("--max-effects", "", "1 to 5 effects");
    if (options.evaluations_per_parameter < 2) throw InputError("--evals", "", "at least 2 evaluations per parameter");
    if (options.refit_top < 0) throw InputError("--refit-top", "", "a number of candidates >= 0 (0: refit every one)");
    for (const std::string& t : options.types) {
        const auto& known = diagnose::proposed_types();
        if (std::find(known.begin(), known.end(), t) == known.end()) {
            std::string list;
            for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
            throw InputError("--types", "", "effect types the diagnosis proposes (" + list + "), got '" + t + "'");
        }
    }
    diagnose::DiagnoseOptions run;
    run.split.kind = diagnose::parse_split_kind(options.split, "--split");
    run.alpha = options.alpha;
    run.max_effects = options.max_effects;
    run.candidates.types = options.types;
    run.candidates.locations = options.locations;
    run.candidates.only = options.only;
    run.inverse_dynamics = !options.no_inverse_dynamics;
    run.profile = !options.wald_only;
    run.refit_top = options.refit_top;
    run.fit.evaluations_per_parameter = options.evaluations_per_parameter;
    run.threads = options.threads;

    const nlohmann::json case_json = effective_case_json(options.case_file, options.overrides);
    const Case c = case_from_json(case_json, options.case_file);
    const CaseTrial trial = case_trial(c);
    nlohmann::json case_markers = nullptr;
    if (case_json.contains("evidence") && case_json["evidence"].is_object() && case_json["evidence"].contains("markers"))
        case_markers = case_json["evidence"]["markers"];
    const MeasuredData data =
        measured::load_measured_data(options.data, trial.body, trial.scene, case_markers, options.case_file);
    if (data.valid_samples() == 0) throw InputError(options.data.front(), "", "measured samples (the files hold none)");

    for (const std::string& id : options.only) {
        const auto colon = id.find(':');
        try {
            if (colon == std::string::npos) throw std::invalid_argument("no ':'");
            diagnose::make_candidate(id.substr(0, colon), id.substr(colon + 1), trial.body, trial.scene, 1.0);
        } catch (const std::invalid_argument& e) {
            throw InputError("--candidate", id, std::string("a candidate type:location of the case's body and scene (") +
                                                    e.what() + ")");
        }
    }
    const bool show_progress = !options.quiet && isatty(fileno(stderr));
    if (show_progress)
        run.progress = [](const std::string& text) { std::cerr << "\r\033[K" << text << std::flush; };
    const auto start = std::chrono::steady_clock::now();
    const diagnose::Diagnosis d = diagnose::diagnose(case_json, options.case_file, data, run);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (show_progress) std::cerr << "\r\033[K";

    nlohmann::json record = diagnose::diagnosis_to_json(d);
    record["data_files"] = options.data;
    record["overrides"] = options.overrides;
    record["extended_case_file"] = "extended_case.json";
    // The extended case must read back as a case before anything is written.
    case_trial(case_from_json(d.extended_case, options.case_file));
    const std::string extended = d.extended_case.dump(1) + "\n";
    const std::string diagnosis = record.dump(2) + "\n";
    const std::string report = reports::diagnosis_report_html(record);

    const std::filesystem::path out(options.out);
    ensure_directory(out);
    write_file_atomically(out / "extended_case.json", extended);
    write_file_atomically(out / "report.html", report);
    write_file_atomically(out / "diagnosis.json", diagnosis);  // last: a folder with one is complete
    if (!options.quiet) {
        std::cout << "baseline: chi2/sample " << record["baseline"]["chi2_per_sample"].get<double>() << " over "
                  << d.train_samples + d.held_samples << " samples (" << d.held_samples << " held out, split "
                  << diagnose::to_string(d.split.kind) << ")\n";
        for (const auto& text : record["baseline"]["residuals"]["where_and_when"]) {
            std::cout << "  " << text.get<std::string>() << "\n";
        }
        if (!d.rounds.empty()) {
            const diagnose::DiagnosisRound& first = d.rounds.front();
            const auto& ranked = first.ranked;
            std::cout << "candidates (round 1, by held-out gain";
            if (first.refit_top > 0) {
                const auto refitted = std::count_if(ranked.begin(), ranked.end(), [](const auto& r) { return !r.fit.screened; });
                std::cout << "; all " << ranked.size() << " screened, " << refitted << " refitted";
            }
            std::cout << "):\n";
            for (std::size_t i = 0; i < ranked.size() && i < 8; ++i)
                std::cout << "  " << i + 1 << ". " << ranked[i].candidate.id << ": gain " << ranked[i].held_out_gain
                          << ", p " << ranked[i].test.p_value << (ranked[i].significant ? " (significant)" : "")
                          << (ranked[i].fit.screened ? " [screened only]" : "") << "\n";
        }
        for (std::size_t r = 0; r < d.rounds.size(); ++r)
            for (const auto& c : d.rounds[r].controls)
                if (c.adopted)
                    std::cout << "round " << r + 1 << ": the base refitted from " << c.from
                              << "'s values without its effect fits better (training chi2 " << c.chi2_train_before
                              << " -> " << c.chi2_train << "); its candidates are scored against that control\n";
        std::cout << d.verdict << "\n";
        std::vector<nlohmann::json> causes;
        if (!record["named_cause"].is_null()) causes.push_back(record["named_cause"]);
        for (const auto& c : record["additional_causes"]) causes.push_back(c);
        for (const auto& c : causes) {
            if (!c["significant_if_autocorrelated"].get<bool>())
                std::cout << "  caution: " << c["id"].get<std::string>() << "'s held-out residuals are serially correlated (rho "
                          << c["held_out_autocorrelation"].get<double>() << "): read as "
                          << c["effective_held_out_samples"].get<double>() << " independent samples instead of "
                          << record["split"]["held_out_samples"].get<int>() << ", its gain has p "
                          << c["p_value_autocorrelated"].get<double>() << ", not significant\n";
            if (c.value("refit_by_profile", false))
                std::cout << "  " << c["id"].get<std::string>()
                          << ": the profile met a lower training chi2 than the fit, which had stopped in a local minimum;"
                             " values from the profile\n";
            if (!c.value("profiles_current", true))
                std::cout << "  caution: the profile moved the fit a second time; the intervals are of the point before "
                             "that move\n";
            for (const auto& p : c["parameters"]) {
                std::cout << "  " << p["name"].get<std::string>() << " " << p["value"].get<double>() << " "
                          << p["unit"].get<std::string>();
                if (p["ci95"].is_array()) {
                    std::cout << ", 95 % " << (p.contains("profile") ? "profile" : "Wald") << " interval ["
                              << p["ci95"][0].get<double>() << ", " << p["ci95"][1].get<double>() << "]";
                    if (p.contains("profile")) {
                        const auto& pr = p["profile"];
                        if (pr["lower_at_bound"].get<bool>() || pr["upper_at_bound"].get<bool>())
                            std::cout << " (reaches the candidate's range bound)";
                        if (!pr["contiguous"].get<bool>()) std::cout << " (not contiguous)";
                        const int minima = pr["local_minima"].get<int>();
                        const double scale = pr["scale"].get<double>();
                        if (!pr["contiguous"].get<bool>() || scale > 2.0)
                            std::cout << "\n    caution: the profile has " << minima << " local minima and the best fit leaves "
                                      << scale << " times the noise's chi2 per degree of freedom; each profile value is "
                                         "a local refit, so the interval is conditional on those refits";
                    }
                }
                std::cout << "\n";
            }
        }
        std::cout << d.simulations << " simulations in " << seconds << " s\n"
                  << "wrote " << (out / "diagnosis.json").string() << ", " << (out / "extended_case.json").string()
                  << " and " << (out / "report.html").string() << "\n";
    }
    return 0;
}

}  // namespace

Runner register_diagnose_command(CLI::App& app) {
    auto options = std::make_shared<DiagnoseCommandOptions>();
    CLI::App* command = app.add_subcommand(
        "diagnose", "Find what the case's simulation lacks against measured data: fit the case's unknowns, refit "
                    "candidate effects on a training part of the data, name a cause when its held-out gain is "
                    "significant; write DIR/diagnosis.json, DIR/extended_case.json and DIR/report.html (docs/diagnose.md).");
    command->add_option("case", options->case_file, "Case JSON")->required()->check(CLI::ExistingFile);
    command->add_option("--data", options->data, "Measured data files (.csv, .trc, .mot, .json scalars or marker mapping)")
        ->required()
        ->expected(1, -1)
        ->check(CLI::ExistingFile);
    command->add_option("--out", options->out, "Output directory")->required();
    command->add_option("--threads", options->threads, "Candidates refitted in parallel (default: all cores)");
    command->add_option("--split", options->split, "Held-out part: channels (default), blocks or later");
    command->add_option("--alpha", options->alpha, "Family-wise level of the test naming a cause (default 0.01)");
    command->add_option("--max-effects", options->max_effects, "Effects named at most: 2 or more looks for further effects by forward selection (default 1)");
    command->add_option("--types", options->types, "Only these effect types (repeatable)");
    command->add_option("--locations", options->locations, "Only these segments, joints or surfaces (repeatable)");
    command->add_option("--candidate", options->only,
                        "Only this candidate, type:location (repeatable), e.g. push:head, segment_inertia:left_upper_arm, "
                        "limb_inertia:left_shoulder (every segment distal to the joint, one mass scale)");
    command->add_flag("--wald-only", options->wald_only,
                      "Named parameters' intervals from the local curvature only, without the profile (cheaper; "
                      "optimistic where the fall is chaotic)");
    command->add_flag("--no-inverse-dynamics", options->no_inverse_dynamics,
                      "Do not propose candidates from inverse-dynamics residuals");
    command->add_option("--evals", options->evaluations_per_parameter,
                        "Refit budget: simulations per fitted value (default 10)");
    command->add_option("--refit-top", options->refit_top,
                        "With more candidates than this, screen each (its parameters, the unknowns held) and refit only "
                        "this many, the best by training chi2, plus any screened one that then ranks first or ties "
                        "(default 8; 0: refit every candidate)");
    command->add_option("--set", options->overrides, "Override a case value (repeatable), as for simulate");
    command->add_flag("--quiet,-q", options->quiet, "No progress and no summary");
    return [options] { return run_diagnose(*options); };
}

}  // namespace fallrecon::app
