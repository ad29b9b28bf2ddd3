// The search: main effects per factor and stage, the objective
// distribution, the objective map over the two most important factors and
// the NLopt convergence trace.

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "html/report_sections.hpp"
#include "svg/svg_plot.hpp"

namespace fallrecon::reports {

using nlohmann::json;

void search_section(HtmlPage& page, const RunFolder& folder) {
    const json& r = folder.reconstruction;
    page.begin_section("search", "The search");
    // Main effects.
    page.heading("Main effects per factor and stage");
    std::vector<std::pair<double, std::string>> importance;
    int plotted = 0;
    for (const json& stage : r["stages"]) {
        if (!stage.is_object() || !stage.contains("main_effects") || !stage["main_effects"].is_array()) continue;
        std::vector<std::string> plots;
        for (const json& effect : stage["main_effects"]) {
            svg::Series s{"mean objective", {}, {}, "#1f77b4", ""};
            for (const json& level : effect.value("levels", json::array()))
                if (level.contains("mean_objective") && level["mean_objective"].is_number()) {
                    s.x.push_back(level.value("value", 0.0));
                    s.y.push_back(level["mean_objective"].get<double>());
                }
            const std::string name = effect.value("name", std::string("?"));
            plots.push_back(svg::line_plot({s}, {stage.value("name", std::string("stage")) + ": " + name, name, "mean objective (m)"},
                                           300, 200, {}, ""));
            if (effect.contains("relative_range") && effect["relative_range"].is_number() && importance.size() < 64)
                importance.push_back({effect["relative_range"].get<double>(), name});
        }
        // The drop rule reads both numbers (docs/search.md, "Screening").
        std::string sizes;
        bool elementary = false;
        for (const json& effect : stage["main_effects"]) {
            if (!effect.contains("relative_range") || !effect["relative_range"].is_number()) continue;
            sizes += (sizes.empty() ? "" : "; ") + effect.value("name", std::string("?")) + " " +
                     shown(100.0 * effect["relative_range"].get<double>(), 1) + " %";
            if (effect.contains("relative_elementary_effect") && effect["relative_elementary_effect"].is_number()) {
                sizes += " (elementary " + shown(100.0 * effect["relative_elementary_effect"].get<double>(), 1) + " %)";
                elementary = true;
            }
        }
        const std::string sizes_text =
            sizes.empty() ? ""
            : elementary  ? " Each factor's range of level means over the mean objective, and (elementary) its mean change between "
                            "neighbouring levels with the other factors held, over the same mean; a factor is dropped only when "
                            "both are below the stage's threshold: " + sizes + "."
                          : " Each factor's range of level means over the mean objective (a factor below the stage's threshold "
                            "is dropped): " + sizes + ".";
        if (!plots.empty()) {
            page.figures_row(plots, "Stage " + stage.value("name", std::string("?")) + " (" + stage.value("design", std::string("?")) +
                                        ", " + std::to_string(stage.value("trials", 0)) + " trials): mean objective at each level." +
                                        sizes_text);
            ++plotted;
        }
        if (stage.contains("dropped") && stage["dropped"].is_array() && !stage["dropped"].empty()) {
            std::string dropped;
            for (const json& d : stage["dropped"]) dropped += (dropped.empty() ? "" : ", ") + d.value("name", std::string("?")) + " = " + shown(d.value("value", 0.0), 4);
            page.paragraph("Dropped after this stage (held at their best level): " + dropped, "note");
        }
    }
    if (plotted == 0) page.missing("no stage recorded main effects (no screening stage)");

    // Objective distribution.
    page.heading("Objective distribution");
    std::vector<double> objectives;
    for (const TrialLine& t : folder.trials)
        if (t.status == "ok") objectives.push_back(t.objective);
    if (objectives.empty())
        page.missing("no valid trial in the stage files (stage-*.jsonl)");
    else
        page.figure(svg::histogram(objectives, 20, {"objective of every valid trial", "objective (m)", "trials"}, 520, 260, "plot-objective-histogram"),
                    std::to_string(objectives.size()) + " valid trials of " + std::to_string(folder.trials.size()) + ".");

    // Objective map over the two most important factors.
    page.heading("Objective map over the two most important factors");
    std::sort(importance.begin(), importance.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    std::vector<std::string> top;
    for (const auto& [range, name] : importance)
        if (std::find(top.begin(), top.end(), name) == top.end() && top.size() < 2) top.push_back(name);
    if (top.size() < 2) {
        page.missing("fewer than two factors with main effects to rank");
    } else {
        std::vector<svg::HeatSample> samples;
        for (const TrialLine& t : folder.trials)
            if (t.status == "ok" && t.values.count(top[0]) && t.values.count(top[1]))
                samples.push_back({t.values.at(top[0]), t.values.at(top[1]), t.objective});
        std::set<double> xs, ys;
        for (const auto& s : samples) xs.insert(s.x), ys.insert(s.y);
        const int cx = static_cast<int>(std::clamp<std::size_t>(xs.size(), 1, 12));
        const int cy = static_cast<int>(std::clamp<std::size_t>(ys.size(), 1, 12));
        if (samples.empty())
            page.missing("trials varying both " + top[0] + " and " + top[1]);
        else
            page.figure(svg::heat_map(samples, cx, cy, {"mean objective over " + top[0] + " and " + top[1], top[0], top[1]}, 520, 320,
                                      "plot-objective-map"),
                        "Each cell: the mean objective of the valid trials in it (other factors averaged over); darker is better.");
    }

    // NLopt convergence.
    page.heading("NLopt convergence");
    page.paragraph("NLopt status: " + r.value("nlopt_status", std::string("not recorded")), "note");
    if (folder.refine_log.empty()) {
        page.missing("the refinement log (refine.jsonl)");
    } else {
        std::map<int, svg::Series> per_start;
        static const char* colors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd"};
        std::map<int, double> best;
        int index = 0;
        for (const TrialLine& t : folder.refine_log) {
            ++index;
            auto& s = per_start[t.start];
            if (s.name.empty()) s = {"start " + std::to_string(t.start + 1), {}, {}, colors[per_start.size() % 5], ""};
            const double v = t.status == "ok" ? t.objective : t.objective_seen;
            best[t.start] = best.count(t.start) ? std::min(best[t.start], v) : v;
            s.x.push_back(t.evaluation > 0 ? t.evaluation : index);
            s.y.push_back(best[t.start]);
        }
        std::vector<svg::Series> series;
        for (auto& [start, s] : per_start) series.push_back(std::move(s));
        page.figure(svg::line_plot(series, {"best objective so far", "evaluation", "objective (m)"}, 520, 260, {}, "plot-nlopt-trace"),
                    "Running minimum of the objective per NLopt start (" + std::to_string(folder.refine_log.size()) + " evaluations).");
    }
    page.end_section();
}

}  // namespace fallrecon::reports
