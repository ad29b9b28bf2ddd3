// Summary, answer and reproducibility sections.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <Eigen/Core>
#include <LinearMath/btScalar.h>
#include <nlopt.h>
#include <nlohmann/json.hpp>
#include <oneapi/tbb/version.h>

#include "fallrecon/version.hpp"
#include "html/report_sections.hpp"
#include "html/sha256.hpp"
#include "io/atomic_file.hpp"
#include "scene/overrides.hpp"

namespace fallrecon::reports {

using nlohmann::json;

namespace {

std::string surface_text(const Surface& s) {
    std::ostringstream out;
    if (s.type == SurfaceType::box)
        out << s.name << ": box " << shown(s.size_m.x(), 2) << " x " << shown(s.size_m.y(), 2) << " x "
            << shown(s.size_m.z(), 2) << " m at (" << shown(s.center_m.x(), 2) << ", " << shown(s.center_m.y(), 2)
            << ", " << shown(s.center_m.z(), 2) << ")";
    else
        out << s.name << ": plane through (" << shown(s.center_m.x(), 2) << ", " << shown(s.center_m.y(), 2) << ", "
            << shown(s.center_m.z(), 2) << ") with normal (" << shown(s.normal.x(), 2) << ", " << shown(s.normal.y(), 2)
            << ", " << shown(s.normal.z(), 2) << ")";
    return out.str();
}

const json* object_at(const json& j, const char* key) {
    return j.contains(key) && j[key].is_object() ? &j[key] : nullptr;
}

}  // namespace

void summary_section(HtmlPage& page, const RunFolder& folder) {
    const Case& c = folder.the_case;
    page.begin_section("summary", "Summary");
    std::vector<std::vector<Cell>> rows;
    rows.push_back({text_cell("case"), text_cell(c.name)});
    if (!c.description.empty()) rows.push_back({text_cell("description"), text_cell(c.description)});
    rows.push_back({text_cell("folder kind"),
                    text_cell(folder.kind == FolderKind::simulate ? "a single simulation (fallrecon simulate)"
                                                                  : "a reconstruction (fallrecon reconstruct)")});
    rows.push_back({text_cell("body"), text_cell(folder.body.name + " (" + std::to_string(folder.body.segments.size()) +
                                                 " segments)")});
    if (folder.body.height_m > 0) rows.push_back({text_cell("subject height (m)"), number_cell(folder.body.height_m, 2, "height_m")});
    rows.push_back({text_cell("subject mass (kg)"), number_cell(folder.body.total_mass_kg(), 1, "mass_kg")});
    if (!folder.body.sex.empty()) rows.push_back({text_cell("sex"), text_cell(folder.body.sex)});
    rows.push_back({text_cell("anthropometric source"), text_cell(folder.body.source.empty() ? "not recorded" : folder.body.source)});
    for (const Surface& s : c.scene.surfaces) rows.push_back({text_cell("scene surface"), text_cell(surface_text(s))});
    if (folder.run) {
        const json& r = folder.run->result;
        rows.push_back({text_cell("status"), text_cell(r["status"].get<std::string>() +
                                                       (r.contains("status_reason") && r["status_reason"].is_string()
                                                            ? " (" + r["status_reason"].get<std::string>() + ")"
                                                            : ""))});
        rows.push_back({text_cell("end time (s)"), number_cell(r["end_time_s"].get<double>(), 3, "end_time_s")});
        rows.push_back({text_cell("head peak contact force (N)"), number_cell(r["head_peak_force_N"].get<double>(), 0, "head_peak_force_N")});
        rows.push_back({text_cell("HIC15"), number_cell(r["hic15"].get<double>(), 1, "hic15")});
    }
    if (folder.kind == FolderKind::reconstruct) {
        const json& best = folder.reconstruction["best"];
        rows.push_back({text_cell("question"),
                        text_cell("which initial conditions make the simulated body come to rest where it was found?")});
        if (best.is_object())
            rows.push_back({text_cell("answer: best objective (m)"), number_cell(best["objective_m"].get<double>(), 4, "best_objective_m")});
        else
            rows.push_back({text_cell("answer"), text_cell("no valid trial: every simulation failed or was unstable")});
    }
    page.table({"item", "value"}, rows, "summary-table");
    page.end_section();
}

// The best fit simulated again at a finer resolution and with its unknowns
// nudged: what its objective owes to the step, the solver's iteration count
// and the model's own determinacy.
static void numerical_checks_table(HtmlPage& page, const json& best) {
    const json* checks = best.contains("numerical_checks") && best["numerical_checks"].is_array()
                             ? &best["numerical_checks"] : nullptr;
    page.heading("The best fit at a finer resolution and nudged");
    if (!checks || checks->empty()) {
        page.missing("no numerical check was run for this reconstruction");
        return;
    }
    std::vector<std::vector<Cell>> rows;
    for (const json& c : *checks) {
        const std::string variant = c.value("variant", std::string("?"));
        const bool valid = c.contains("objective_m") && c["objective_m"].is_number();
        const std::string path = c.value("path", std::string());
        const bool nudge = path == "unknowns";
        // A switch (simulation.single_point_contacts) reads as true or false.
        const json as_set = nudge ? json(nullptr) : case_value_from_number(path, c.value("value", 0.0));
        char fraction[32];
        std::snprintf(fraction, sizeof fraction, "%.0e", c.value("value", 0.0));
        rows.push_back({text_cell(variant),
                        nudge ? Cell{std::string("each unknown moved by ") + fraction + " of its range", "check_value:" + variant,
                                     exact(c.value("value", 0.0))}
                        : as_set.is_boolean() ? Cell{as_set.get<bool>() ? "true" : "false", "check_value:" + variant,
                                                      exact(c.value("value", 0.0))}
                        : as_set.is_string() ? Cell{as_set.get<std::string>(), "check_value:" + variant, exact(c.value("value", 0.0))}
                                             : number_cell(c.value("value", 0.0), 6, "check_value:" + variant),
                        valid ? number_cell(c["objective_m"].get<double>(), 4, "check_objective:" + variant)
                              : text_cell(c.value("status", std::string("not run"))),
                        valid ? number_cell(c["change_m"].get<double>(), 4, "check_change:" + variant) : text_cell("-")});
    }
    page.paragraph("The same initial conditions simulated again with half the step, with twice the solver "
                   "iterations, with every contact resolved in time (the setting at which the stairwell "
                   "design converges in the step), with the other contact-point model (one point per touching "
                   "pair, or the up to four points Bullet keeps, each with the pair's whole stiffness), with "
                   "the other hard-stop model (rigid limits, or the published stop law), with the other "
                   "integrator (midpoint steps, or Bullet's semi-implicit Euler), and with every unknown moved by a part in a billion of its "
                   "range, far below anything the evidence could resolve. A change comparable to the tolerance means the fit "
                   "depends on the numerical resolution or is decided by the fall's own sensitivity, not only "
                   "on the evidence (docs/engine.md, convergence).", "note");
    page.table({"variant", "setting", "objective (m)", "change (m)"}, rows, "numerical-checks");
}

void answer_section(HtmlPage& page, const RunFolder& folder) {
    const json& r = folder.reconstruction;
    page.begin_section("answer", "Answer: best initial conditions and hypotheses");
    const json& best = r["best"];
    const json* consistent = object_at(r, "consistent_set");
    const json* ranges = consistent ? object_at(*consistent, "unknowns") : nullptr;
    if (!best.is_object()) {
        page.missing("no best trial (every trial failed, went unstable or hit the time limit)");
    } else {
        page.paragraph("Best objective: " + shown(best["objective_m"].get<double>(), 4) + " m" +
                       (best.contains("origin") ? " (from " + best.value("origin", std::string()) + ")" : ""));
        std::vector<std::vector<Cell>> rows;
        for (const auto& [name, value] : best["unknowns"].items()) {
            std::vector<Cell> row{text_cell(name), number_cell(value.get<double>(), 4, "unknown:" + name)};
            if (ranges && ranges->contains(name)) {
                row.push_back(number_cell((*ranges)[name]["min"].get<double>(), 4, "consistent_min:" + name));
                row.push_back(number_cell((*ranges)[name]["max"].get<double>(), 4, "consistent_max:" + name));
            } else {
                row.push_back(text_cell("none"));
                row.push_back(text_cell("none"));
            }
            rows.push_back(std::move(row));
        }
        page.heading("Best initial conditions and the consistent ranges");
        if (consistent)
            page.paragraph("The consistent set holds every evaluated condition whose objective is within " +
                           shown(consistent->value("tolerance_m", 0.0), 3) + " m (" + consistent->value("rule", std::string("")) +
                           "): " + std::to_string(consistent->value("trials", 0)) + " trials.", "note");
        page.table({"unknown", "best", "consistent min", "consistent max"}, rows, "best-unknowns");
        page.heading("Per-segment distances of the best fit");
        std::vector<std::vector<Cell>> seg_rows;
        for (const auto& [name, value] : best["per_segment_m"].items())
            seg_rows.push_back({text_cell(name), number_cell(value.get<double>(), 4, "per_segment:" + name)});
        page.table({"segment", "distance (m)"}, seg_rows, "per-segment");
        numerical_checks_table(page, best);
    }
    page.heading("Hypotheses");
    if (r["hypotheses"].empty()) {
        page.missing("the case states no hypotheses");
    } else {
        std::vector<std::vector<Cell>> rows;
        for (const json& h : r["hypotheses"]) {
            const std::string name = h.value("name", std::string("?"));
            const bool supported = h.value("supported", false);
            Cell objective = h.contains("best_objective_m") && h["best_objective_m"].is_number()
                                 ? number_cell(h["best_objective_m"].get<double>(), 4, "hypothesis:" + name)
                                 : text_cell("no valid trial");
            const bool checked = h.contains("numerical_checks") && !h["numerical_checks"].empty();
            const bool robust = h.value("verdict_robust", true);
            rows.push_back({text_cell(name), text_cell(h.value("description", std::string())), objective,
                            Cell{supported ? "supported" : "not supported", "supported:" + name, supported ? "true" : "false"},
                            checked ? Cell{robust ? "same verdict" : "verdict changes", "robust:" + name,
                                           robust ? "true" : "false"}
                                    : text_cell("not checked")});
        }
        page.table({"hypothesis", "description", "best objective (m)", "evidence", "finer resolution, nudged"}, rows,
                   "hypotheses");
    }
    page.end_section();
}

void reproducibility_section(HtmlPage& page, const RunFolder& folder, const ReportContext& context) {
    page.begin_section("reproducibility", "Reproducibility");
    std::vector<std::vector<Cell>> rows;
    const std::string effective = folder.case_json.dump(2) + "\n";
    rows.push_back({text_cell("case file (as run)"), text_cell(folder.case_file.empty() ? "not recorded" : folder.case_file)});
    std::error_code ec;
    if (!folder.case_file.empty() && std::filesystem::is_regular_file(folder.case_file, ec))
        rows.push_back({text_cell("SHA-256 of the case file (read now)"),
                        Cell{sha256_hex(read_text_file(folder.case_file)), "case_file_sha256", ""}});
    else
        rows.push_back({text_cell("SHA-256 of the case file"), text_cell("not available: the case file is not at its recorded path")});
    rows.push_back({text_cell("SHA-256 of the effective case below"), Cell{sha256_hex(effective), "effective_case_sha256", ""}});
    const json& record = folder.run ? folder.run->result : folder.reconstruction;
    rows.push_back({text_cell("fallrecon version of the results"), text_cell(record.value("fallrecon_version", std::string("?")))});
    rows.push_back({text_cell("fallrecon version of this report"), text_cell(kVersion)});
    int nlopt_major = 0, nlopt_minor = 0, nlopt_bugfix = 0;
    nlopt_version(&nlopt_major, &nlopt_minor, &nlopt_bugfix);
    const std::string libraries =
        "Bullet " + std::to_string(BT_BULLET_VERSION / 100) + "." + std::to_string(BT_BULLET_VERSION % 100) +
        (kBulletDoublePrecision ? " (double precision)" : " (single precision)") + ", Eigen " +
        std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
        std::to_string(EIGEN_MINOR_VERSION) + ", nlohmann-json " + std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
        std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." + std::to_string(NLOHMANN_JSON_VERSION_PATCH) + ", NLopt " +
        std::to_string(nlopt_major) + "." + std::to_string(nlopt_minor) + "." + std::to_string(nlopt_bugfix) +
        ", oneTBB " + std::to_string(TBB_VERSION_MAJOR) + "." + std::to_string(TBB_VERSION_MINOR);
    rows.push_back({text_cell("libraries (of the fallrecon build writing this report)"), Cell{libraries, "libraries", ""}});
    if (folder.kind == FolderKind::reconstruct) {
        const json& r = folder.reconstruction;
        if (r.contains("threads")) rows.push_back({text_cell("threads"), Cell{std::to_string(r.value("threads", 0)), "threads", std::to_string(r.value("threads", 0))}});
        if (r.contains("wall_time_s") && r["wall_time_s"].is_number())
            rows.push_back({text_cell("wall time (s)"), number_cell(r["wall_time_s"].get<double>(), 1, "wall_time_s")});
        rows.push_back({text_cell("simulations run"), text_cell(std::to_string(r.value("evaluations", 0)))});
        std::string seeds;
        for (const json& s : r["stages"])
            if (s.is_object() && s.contains("seed")) seeds += (seeds.empty() ? "" : ", ") + s.value("name", std::string("stage")) + " " + s["seed"].dump();
        if (r.contains("refine") && r["refine"].is_object() && r["refine"].contains("seed"))
            seeds += (seeds.empty() ? "" : ", ") + std::string("refine ") + r["refine"]["seed"].dump();
        rows.push_back({text_cell("seeds"), text_cell(seeds.empty() ? "not recorded" : seeds)});
        std::string command;
        if (r.contains("command_line") && r["command_line"].is_array())
            for (const json& a : r["command_line"]) command += (command.empty() ? "" : " ") + (a.is_string() ? a.get<std::string>() : a.dump());
        rows.push_back({text_cell("command line"), text_cell(command.empty() ? "not recorded" : command)});
    } else {
        rows.push_back({text_cell("threads"), text_cell("1 (a single simulation runs on one thread)")});
        rows.push_back({text_cell("wall time"), text_cell("not recorded by fallrecon simulate")});
        rows.push_back({text_cell("command line"),
                        text_cell("fallrecon simulate " + (folder.case_file.empty() ? std::string("CASE.json") : folder.case_file) +
                                  " --out " + folder.dir.string() + "   (--set overrides are already folded into the "
                                  "effective case: save it below as a file and simulate that file to reproduce exactly)")});
    }
    if (folder.run && folder.run->result.contains("settings") && folder.run->result["settings"].is_object())
        rows.push_back({text_cell("engine settings used"), text_cell(folder.run->result["settings"].dump())});
    if (!context.command_line.empty()) rows.push_back({text_cell("report written by"), text_cell(context.command_line)});
    page.table({"item", "value"}, rows, "reproducibility-table");
    page.heading("Effective case (after --set overrides)");
    page.preformatted(effective, "effective-case");
    page.end_section();
}

}  // namespace fallrecon::reports
