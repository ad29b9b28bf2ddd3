#include "html/sections_diagnosis.hpp"

#include "svg/svg_plot.hpp"

namespace fallrecon::reports {

using nlohmann::json;

namespace {

double number(const json& j, const char* key) {
    return j.contains(key) && j[key].is_number() ? j[key].get<double>() : 0.0;
}

std::vector<double> numbers(const json& j, const char* key) {
    std::vector<double> out;
    if (j.contains(key) && j[key].is_array())
        for (const json& x : j[key])
            if (x.is_number()) out.push_back(x.get<double>());
    return out;
}

std::string interval_text(const json& x) {
    if (!x.is_array() || x.size() != 2 || !x[0].is_number() || !x[1].is_number()) return "-";
    return shown(x[0].get<double>(), 4) + " to " + shown(x[1].get<double>(), 4);
}

// The named causes' parameters with their intervals, and each profile drawn.
void named_causes(HtmlPage& page, const json& d) {
    std::vector<json> causes;
    if (d.contains("named_cause") && d["named_cause"].is_object()) causes.push_back(d["named_cause"]);
    for (const json& c : d.value("additional_causes", json::array())) causes.push_back(c);
    if (causes.empty()) return;
    page.heading("Named causes and their parameters");
    std::vector<std::vector<Cell>> rows;
    std::vector<std::string> svgs;
    for (const json& c : causes) {
        const std::string id = c.value("id", std::string("?"));
        for (const json& p : c.value("parameters", json::array())) {
            std::string notes;
            if (c.value("refit_by_profile", false)) notes += "moved by the profile from a local minimum; ";
            if (!c.value("profiles_current", true)) notes += "moved again after the profiles: intervals of the point before; ";
            if (!c.value("significant_if_autocorrelated", true))
                notes += "not significant if its serially correlated held-out residuals (rho " +
                         shown(number(c, "held_out_autocorrelation"), 3) + ") are weighed as " +
                         shown(number(c, "effective_held_out_samples"), 1) + " independent samples (p " +
                         shown(number(c, "p_value_autocorrelated"), 3) + "); ";
            if (p.contains("profile")) {
                const json& pr = p["profile"];
                if (!pr.value("contiguous", true)) notes += "not contiguous; ";
                if (pr.value("lower_at_bound", false) || pr.value("upper_at_bound", false)) notes += "reaches a bound; ";
                notes += std::to_string(pr.value("local_minima", 0)) + " local minima; s = " + shown(number(pr, "scale"), 2);
                std::vector<double> x, y;
                const double best = number(pr, "best_chi2_train");
                for (const json& point : pr.value("points", json::array()))
                    if (point.is_array() && point.size() == 2 && point[1].is_number()) {
                        x.push_back(point[0].get<double>());
                        y.push_back(point[1].get<double>() - best);
                    }
                const svg::Series profile{"profile", x, y, "#1f77b4", ""};
                svgs.push_back(svg::line_plot({profile},
                                              {id + ": " + p.value("name", std::string("?")), p.value("unit", std::string("")),
                                               "training chi2 - lowest"},
                                              360, 220));
            }
            rows.push_back({text_cell(id), text_cell(p.value("name", std::string("?"))),
                            number_cell(number(p, "value"), 4), text_cell(p.value("unit", std::string(""))),
                            text_cell(interval_text(p.value("ci95", json()))),
                            text_cell(interval_text(p.value("wald_ci95", json()))), text_cell(notes)});
        }
    }
    page.table({"cause", "parameter", "value", "unit", "95 % interval (profile)", "Wald 95 %", "notes"}, rows,
               "diagnosis-named-causes");
    if (!svgs.empty())
        page.figures_row(svgs, "Profiles: the parameter held at each value, everything else refitted to the training data "
                               "(docs/diagnose.md, Uncertainty). The interval is where the curve stays within 3.84 s of "
                               "its lowest point.");
}

}  // namespace

void diagnosis_section(HtmlPage& page, const json& d) {
    page.begin_section("diagnosis", "Diagnosis");
    page.paragraph("Verdict: " + d.value("verdict", std::string("?")));
    const json base = d.value("baseline", json::object());
    page.paragraph("Baseline (the case's own unknowns fitted to the training data): chi2 per sample " +
                   shown(number(base, "chi2_per_sample"), 2) + "; held-out gain of the final model " +
                   shown(number(d, "held_out_gain"), 1) + " (" + shown(100.0 * number(d, "held_out_gain_fraction"), 1) +
                   " % of the baseline's held-out chi2).");
    named_causes(page, d);
    if (base.contains("residuals") && base["residuals"].contains("where_and_when")) {
        std::string text;
        for (const json& w : base["residuals"]["where_and_when"])
            if (w.is_string()) text += w.get<std::string>() + "\n";
        if (!text.empty()) {
            page.heading("Where and when the baseline departs");
            page.preformatted(text);
        }
    }
    const json rounds = d.value("rounds", json::array());
    for (std::size_t r = 0; r < rounds.size(); ++r) {
        page.heading("Candidates, round " + std::to_string(r + 1) + " (named when p < " +
                     shown(number(rounds[r], "threshold_p"), 6) + ")");
        std::vector<std::vector<Cell>> rows;
        const json candidates = rounds[r].value("candidates", json::array());
        for (const json& c : candidates) {
            std::string parameters;
            const json fitted = c.value("parameters", json::object());
            for (const auto& [name, value] : fitted.items())
                parameters += (parameters.empty() ? "" : ", ") + name + " " + (value.is_number() ? shown(value.get<double>(), 3) : "?");
            rows.push_back({number_cell(number(c, "rank"), 0), text_cell(c.value("id", std::string("?"))),
                            number_cell(number(c, "held_out_gain"), 1, "held_out_gain"),
                            text_cell(c.contains("p_value") && c["p_value"].is_number() ? exact(c["p_value"].get<double>()) : "?"),
                            number_cell(number(c, "delta_bic"), 1), text_cell(c.value("significant", false) ? "yes" : "no"),
                            text_cell(c.value("fit_stage", std::string("refitted"))), text_cell(parameters)});
        }
        if (rows.empty()) page.missing("candidates of this round");
        else page.table({"rank", "candidate", "held-out gain", "p", "ΔBIC", "significant", "fit", "fitted"}, rows,
                        "diagnosis-round-" + std::to_string(r + 1));
        // What the candidates were scored against, and why (docs/diagnose.md, "Control refit").
        for (const json& control : rounds[r].value("control_refits", json::array()))
            page.paragraph("Control refit of the base from " + control.value("from_candidate", std::string("?")) +
                           "'s fitted values without its effect: training chi2 " +
                           shown(number(control, "chi2_train_before"), 1) + " → " + shown(number(control, "chi2_train"), 1) +
                           (control.value("adopted", false) ? ", lower: the candidates are scored against it."
                                                            : ", not lower: the base is kept."));
        if (rounds[r].contains("refit_top") && rounds[r]["refit_top"].is_number())
            page.paragraph("Every candidate was screened (its parameters, the unknowns held); " +
                           shown(number(rounds[r], "candidates_refitted"), 0) + " were refitted (the " +
                           shown(number(rounds[r], "refit_top"), 0) +
                           " best by training chi2, and any screened one that then ranked first or tied with the first).");
    }
    if (rounds.empty()) page.missing("candidates (none were proposed)");
    const json plots = d.value("residual_plots", json::array());
    std::vector<std::string> svgs;
    for (const json& p : plots) {
        const svg::Series before{"before", numbers(p, "t_before_s"), numbers(p, "before_sigma"), "#d62728", ""};
        const svg::Series after{"after", numbers(p, "t_after_s"), numbers(p, "after_sigma"), "#1f77b4", ""};
        svgs.push_back(svg::line_plot({before, after}, {p.value("label", std::string("?")), "t (s)", "residual (σ)"}, 360, 220));
    }
    if (svgs.empty()) page.missing("residual plots (the baseline departs nowhere)");
    else page.figures_row(svgs, "Normalised residuals (model − measured) / σ of the channels the baseline departs most in: "
                                "baseline (red) and with the named effects (blue).");
    page.end_section();
}

std::string diagnosis_report_html(const json& d) {
    HtmlPage page("fallrecon diagnosis: " + d.value("case_file", std::string("?")));
    diagnosis_section(page, d);
    return page.str();
}

}  // namespace fallrecon::reports
