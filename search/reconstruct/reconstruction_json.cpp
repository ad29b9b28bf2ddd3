#include "search/reconstruct/reconstruction_json.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "fallrecon/version.hpp"

namespace fallrecon::reconstruct {

namespace {

using nlohmann::json;

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json factors_json(const std::vector<search::Factor>& factors) {
    json out = json::array();
    for (const search::Factor& f : factors)
        out.push_back({{"name", f.name}, {"path", f.path}, {"min", f.min}, {"max", f.max}, {"levels", f.levels}});
    return out;
}

json fixed_json(const std::vector<search::FixedFactor>& fixed) {
    json out = json::array();
    for (const search::FixedFactor& f : fixed) out.push_back({{"name", f.name}, {"path", f.path}, {"value", f.value}});
    return out;
}

json trial_json(const EvaluatedTrial& t) {
    json values = json::object();
    for (const auto& [name, value] : unknown_values(t.point)) values[name] = value;
    json per_segment = json::object();
    for (const auto& [name, value] : t.outcome.per_segment) per_segment[name] = value;
    return {{"unknowns", values}, {"objective_m", t.outcome.objective}, {"per_segment_m", per_segment},
            {"status", t.outcome.status}, {"origin", t.origin}};
}

std::string fmt(double v, int digits) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
    return buffer;
}

json checks_json(const std::vector<NumericalCheck>& checks) {
    json out = json::array();
    for (const NumericalCheck& c : checks) {
        json check = {{"variant", c.variant.name},
                      {"path", c.variant.path},
                      {"value", c.variant.value},
                      {"objective_m", search::is_valid(c.outcome) ? json(c.outcome.objective) : json(nullptr)},
                      {"status", c.outcome.status},
                      {"change_m", search::is_valid(c.outcome) ? json(c.change) : json(nullptr)}};
        if (!c.variant.nudges.empty()) {
            json nudges = json::object();
            for (const UnknownNudge& n : c.variant.nudges) nudges[n.path] = n.offset;
            check["nudge_offsets"] = nudges;  // path -> offset (reversed where it would leave the range)
        }
        if (!c.variant.also.empty()) {
            json also = json::object();
            for (const auto& [path, value] : c.variant.also) also[path] = value;
            check["also_sets"] = also;  // path -> value, set together with `path`
        }
        out.push_back(std::move(check));
    }
    return out;
}

// "half step 0.31 m (+0.19), twice the solver iterations 0.13 m (+0.01),
// 4 nudges 0.11-0.25 m" (the nudges as one range; a failed one by its status).
std::string checks_text(const std::vector<NumericalCheck>& checks, const std::string& unit) {
    std::string text;
    int nudges = 0;
    double low = 0.0, high = 0.0;
    std::string nudge_failures;
    for (const NumericalCheck& c : checks) {
        if (!c.variant.nudges.empty()) {
            if (!search::is_valid(c.outcome)) {
                nudge_failures += (nudge_failures.empty() ? "" : ", ") + c.variant.name + " " + c.outcome.status;
                continue;
            }
            low = nudges == 0 ? c.outcome.objective : std::min(low, c.outcome.objective);
            high = nudges == 0 ? c.outcome.objective : std::max(high, c.outcome.objective);
            ++nudges;
            continue;
        }
        if (!text.empty()) text += ", ";
        text += c.variant.name + " ";
        text += search::is_valid(c.outcome)
                    ? fmt(c.outcome.objective, 3) + unit + " (" + (c.change >= 0 ? "+" : "") + fmt(c.change, 3) + ")"
                    : c.outcome.status;
    }
    if (nudges > 0)
        text += (text.empty() ? "" : ", ") + std::to_string(nudges) + (nudges == 1 ? " nudge " : " nudges ") +
                fmt(low, 3) + (nudges == 1 ? "" : "-" + fmt(high, 3)) + unit;
    if (!nudge_failures.empty()) text += (text.empty() ? "" : ", ") + nudge_failures;
    return text;
}

}  // namespace

json stage_to_json(const search::StageSummary& stage) {
    json s = {{"name", stage.name},
              {"design", search::to_string(stage.design.kind)},
              {"seed", stage.design.seed},
              {"trials", stage.design.points.size()},
              {"evaluated", stage.evaluated},
              {"resumed", stage.resumed},
              {"results_file", stage.results_file},
              {"factors", factors_json(stage.design.factors)},
              {"fixed", fixed_json(stage.design.fixed)},
              {"dropped", fixed_json(stage.dropped)},
              {"next_factors", factors_json(stage.next_factors)}};
    json effects = json::array();
    if (stage.screening) {
        s["valid_trials"] = stage.screening->valid_trials;
        s["overall_mean"] = stage.screening->overall_mean;
        for (const search::MainEffect& e : stage.screening->effects) {
            json levels = json::array();
            for (const search::LevelEffect& l : e.levels)
                levels.push_back({{"level", l.level}, {"value", l.value},
                                  {"mean_objective", number_or_null(l.mean_objective)}, {"trials", l.trials}});
            effects.push_back({{"name", e.name}, {"range", number_or_null(e.range)},
                               {"relative_range", number_or_null(e.relative_range)},
                               {"elementary_effect", number_or_null(e.elementary_effect)},
                               {"relative_elementary_effect", number_or_null(e.relative_elementary_effect)},
                               {"elementary_pairs", e.elementary_pairs}, {"best_level", e.best_level},
                               {"best_value", e.best_value}, {"levels", levels}});
        }
    }
    s["main_effects"] = effects;
    if (stage.best) {
        json values = json::object();
        for (const auto& [name, value] : unknown_values(stage.best->point)) values[name] = value;
        s["best"] = {{"trial", stage.best->point.trial}, {"unknowns", values}, {"objective_m", stage.best->outcome.objective}};
    } else {
        s["best"] = nullptr;
    }
    return s;
}

json reconstruction_to_json(const Reconstruction& r, const ReconstructionSpec& spec, const RunRecord& run) {
    json out;
    out["format"] = "fallrecon-reconstruction";
    out["version"] = 1;
    out["fallrecon_version"] = kVersion;
    out["case_file"] = run.case_file;
    out["command_line"] = run.command_line;
    out["objective"] = {{"preset", spec.objective.preset}, {"segments", spec.objective.segments},
                        {"metric", to_string(spec.objective.metric)}};
    out["best"] = r.best ? trial_json(*r.best) : json(nullptr);
    if (r.best) {
        out["best"]["numerical_checks"] = checks_json(r.numerical_checks);
        out["best"]["largest_numerical_change_m"] =
            r.numerical_checks.empty() ? json(nullptr) : number_or_null(largest_change(r.numerical_checks));
    }
    out["stages"] = json::array();
    for (const search::StageSummary& s : r.search.stages) out["stages"].push_back(stage_to_json(s));
    json refine = nullptr;
    if (r.search.refine) {
        refine = {{"algorithm", spec.plan.refine->options.algorithm}, {"seed", spec.plan.refine->options.seed},
                  {"max_evals", spec.plan.refine->options.max_evals}, {"best_start", r.search.refine->best_start},
                  {"starts", json::array()}};
        for (const search::StartResult& s : r.search.refine->starts)
            refine["starts"].push_back({{"start", s.start}, {"result_code", s.result_code}, {"evaluations", s.evaluations},
                                        {"best_objective_m", number_or_null(s.best_objective)}});
    }
    out["refine"] = refine;
    out["nlopt_status"] = r.nlopt_status;
    out["hypotheses"] = json::array();
    for (const HypothesisResult& h : r.hypotheses) {
        out["hypotheses"].push_back({{"name", h.name},
                                     {"description", h.description},
                                     {"best_objective_m", number_or_null(h.best_objective)},
                                     {"supported", h.supported},
                                     {"best", h.best ? trial_json(*h.best) : json(nullptr)},
                                     {"factors", factors_json(h.factors)},
                                     {"fixed", fixed_json(h.fixed)},
                                     {"has_fix", h.has_fix},
                                     {"candidates", h.candidates},
                                     {"design_trials", h.design_trials},
                                     {"evaluations", h.evaluations},
                                     {"nlopt_status", h.nlopt_status},
                                     {"numerical_checks", checks_json(h.numerical_checks)},
                                     {"verdict_robust", h.verdict_robust}});
    }
    json ranges = json::object();
    for (const UnknownRange& u : r.consistent.ranges) ranges[u.name] = {{"min", u.min}, {"max", u.max}};
    out["consistent_set"] = {{"tolerance_m", r.consistent.tolerance_m}, {"rule", r.consistent.rule},
                             {"trials", r.consistent.trials}, {"unknowns", ranges}};
    out["evaluations"] = r.evaluations;
    out["resumed"] = r.resumed;
    out["wall_time_s"] = r.wall_time_s;
    out["threads"] = r.threads;
    out["case"] = run.effective_case;
    return out;
}

std::string reconstruction_summary(const Reconstruction& r, const ReconstructionSpec& spec) {
    std::ostringstream out;
    const std::string metric = to_string(spec.objective.metric);
    const std::string unit = spec.objective.metric == Metric::weighted ? "" : " m";
    if (r.best) {
        out << "best fit: objective " << fmt(r.best->outcome.objective, 3) << unit << " (" << metric << " over "
            << spec.objective.segments.size() << " segments, from " << r.best->origin << ")\n";
        for (const auto& [name, value] : unknown_values(r.best->point)) out << "  " << name << " = " << fmt(value, 4) << "\n";
        out << "per segment:";
        for (const auto& [name, value] : r.best->outcome.per_segment) out << "  " << name << " " << fmt(value, 3);
        out << "\n";
        if (!r.numerical_checks.empty())
            out << "the best fit simulated again: " << checks_text(r.numerical_checks, unit) << "\n";
    } else {
        out << "no valid trial: every simulation failed, went unstable or hit the time limit\n";
    }
    for (const search::StageSummary& s : r.search.stages) {
        out << "stage " << s.name << ": " << search::to_string(s.design.kind) << ", " << s.design.points.size()
            << " trials";
        if (s.best) out << ", best " << fmt(s.best->outcome.objective, 3) << unit;
        if (s.screening) {
            out << "; effects:";
            for (const search::MainEffect& e : s.screening->effects) {
                out << " " << e.name << " " << fmt(100.0 * e.relative_range, 1) << "%";
                if (std::isfinite(e.relative_elementary_effect))
                    out << " (elementary " << fmt(100.0 * e.relative_elementary_effect, 1) << "%)";
            }
        }
        for (const search::FixedFactor& d : s.dropped) out << "; dropped " << d.name << " at " << fmt(d.value, 4);
        out << "\n";
    }
    out << "NLopt: " << r.nlopt_status << "\n";
    for (const HypothesisResult& h : r.hypotheses)
        out << "hypothesis '" << h.name << "': best " << (std::isfinite(h.best_objective) ? fmt(h.best_objective, 3) : "none")
            << unit << " -> " << (h.supported ? "SUPPORTED" : "not supported") << " (tolerance "
            << fmt(r.consistent.tolerance_m, 3) << unit << ")"
            << (h.verdict_robust ? "" : "; NOT ROBUST: the verdict changes under " + checks_text(h.numerical_checks, unit))
            << "\n";
    out << "consistent set (objective <= " << fmt(r.consistent.tolerance_m, 3) << unit << "): " << r.consistent.trials
        << " evaluated conditions";
    for (const UnknownRange& u : r.consistent.ranges) out << "\n  " << u.name << " in [" << fmt(u.min, 4) << ", " << fmt(u.max, 4) << "]";
    out << "\n" << r.evaluations << " simulations (" << r.resumed << " read back), " << fmt(r.wall_time_s, 1) << " s on "
        << r.threads << " threads\n";
    return out.str();
}

}  // namespace fallrecon::reconstruct
