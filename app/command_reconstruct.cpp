// fallrecon reconstruct: the whole staged search of a case (screen ->
// narrowed full factorial -> NLopt refine), the hypotheses and the
// consistent set, written to DIR/reconstruction.json with a summary on stdout.

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "interrupt.hpp"
#include "search_run_options.hpp"
#include "io/atomic_file.hpp"
#include "scene/overrides.hpp"
#include "simulation_folder.hpp"
#include "search/progress_bar.hpp"
#include "search/reconstruct/output_dir.hpp"
#include "search/reconstruct/prepared_case.hpp"
#include "search/reconstruct/reconstruction_json.hpp"

namespace fallrecon::app {
namespace {

struct ReconstructOptions : SearchRunOptions {
    std::vector<std::string> command_line;
};

int run_reconstruct(const ReconstructOptions& options) {
    using namespace fallrecon::reconstruct;
    const PreparedCase prepared = prepare_case(options.case_file, options.overrides);
    const std::filesystem::path out(options.out);
    claim_output_dir(out, prepared.c.effective_json, options.resume);

    fallrecon::reconstruct::ReconstructOptions run;
    run.threads = options.threads;
    run.output_dir = out.string();
    run.resume = options.resume;
    run.progress = search::make_stderr_progress(options.quiet);
    run.numerical_variants = resolution_variants(prepared.c.settings.step_s, prepared.c.settings.solver_iterations,
                                                 prepared.c.settings.contact_resolution);
    run.numerical_variants.push_back(contact_points_variant(prepared.c.settings.single_point_contacts));
    run.numerical_variants.push_back(stop_model_variant(prepared.c.settings.stop_rows, prepared.c.settings.rigid_stops));
    run.numerical_variants.push_back(integrator_variant(prepared.c.settings.integrator));
    for (NumericalVariant& nudge : nudge_variants(prepared.spec.unknowns, kDefaultNudges))
        run.numerical_variants.push_back(std::move(nudge));
    install_interrupt_handler();
    const Reconstruction result =
        fallrecon::reconstruct::reconstruct(prepared.spec, interruptible(evaluator_factory(prepared, engine_simulate())), run);

    const RunRecord record{prepared.c.effective_json, options.case_file, options.command_line};
    write_file_atomically(out / "reconstruction.json", reconstruction_to_json(result, prepared.spec, record).dump(2) + "\n");
    // The best trial replayed (simulations are deterministic, so this is the
    // very run the search scored) for the report's postures and animation.
    if (result.best) {
        nlohmann::json best_case = prepared.c.effective_json;
        for (const search::FactorValue& v : result.best->point.values)
            set_case_value(best_case, v.path, v.value, "unknowns");
        simulate_case_json_into(out / "best", best_case, options.case_file);
    }
    const std::filesystem::path report = write_report_for(out, "");
    if (!options.quiet)
        std::cout << reconstruction_summary(result, prepared.spec) << "wrote " << (out / "reconstruction.json").string()
                  << "\nreport: " << report.string() << "\n";
    return 0;
}

}  // namespace

Runner register_reconstruct_command(CLI::App& app) {
    auto options = std::make_shared<ReconstructOptions>();
    CLI::App* command = app.add_subcommand(
        "reconstruct", "Find the initial conditions that reproduce the found posture: the case's staged search "
                       "(screen, narrowed full factorial, NLopt refine), its hypotheses and the consistent set; "
                       "write DIR/reconstruction.json and the per-stage results (DIR/stage-*.jsonl).");
    add_search_run_options(command, *options, "Case JSON with evidence, unknowns, objective, search", "run");
    return [options] {
        options->command_line = reconstruct::command_line("reconstruct", options->case_file, options->out, options->threads,
                                             options->resume, options->quiet, options->overrides);
        return run_reconstruct(*options);
    };
}

}  // namespace fallrecon::app
