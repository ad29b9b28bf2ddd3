#include "search/diagnose/fit.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <cctype>
#include <map>
#include <optional>

#include "fallrecon/effects.hpp"
#include "fallrecon/error.hpp"
#include "scene/case_json.hpp"
#include "scene/overrides.hpp"
#include "search/diagnose/model_channels.hpp"
#include "search/designs.hpp"
#include "search/refine.hpp"

namespace fallrecon::diagnose {
namespace {

constexpr double kUnpredictedR2 = 25.0;
constexpr double kInvalidObjective = 1.0e300;

bool predictable(const BodyModel& body, const MeasuredChannel& c) {
    if (c.kind == ChannelKind::force) return c.axis < 0 && body.segment_index(c.subject) >= 0;
    return true;
}

// The value at a dotted path of a case JSON, if it is a number.
std::optional<double> number_at(const nlohmann::json& j, const std::string& dotted) {
    const nlohmann::json* node = &j;
    std::size_t begin = 0;
    while (begin <= dotted.size()) {
        const std::size_t end = std::min(dotted.find('.', begin), dotted.size());
        const std::string key = dotted.substr(begin, end - begin);
        if (node->is_object() && node->contains(key)) node = &(*node)[key];
        else if (node->is_array() && !key.empty() && std::all_of(key.begin(), key.end(), ::isdigit) &&
                 std::stoul(key) < node->size())
            node = &(*node)[std::stoul(key)];
        else return std::nullopt;
        begin = end + 1;
    }
    if (node->is_number()) return node->get<double>();
    return std::nullopt;
}

}  // namespace

const char* to_string(SplitKind kind) {
    switch (kind) {
        case SplitKind::channels: return "channels";
        case SplitKind::blocks: return "blocks";
        case SplitKind::later: return "later";
    }
    return "channels";
}

SplitKind parse_split_kind(const std::string& text, const std::string& source) {
    if (text == "channels") return SplitKind::channels;
    if (text == "blocks") return SplitKind::blocks;
    if (text == "later") return SplitKind::later;
    throw InputError(source, "", "\"channels\", \"blocks\" or \"later\", got '" + text + "'");
}

DataScorer::DataScorer(const BodyModel& body, const MeasuredData& data, const SplitOptions& options) : data_(&data) {
    for (const MeasuredChannel& c : data.channels)
        for (const MeasuredSample& s : c.samples)
            if (std::isfinite(s.value) && std::isfinite(s.t_s)) end_time_s_ = std::max(end_time_s_, s.t_s);
    std::map<std::string, int> subjects;  // kind + subject -> order of first appearance
    for (const MeasuredChannel& c : data.channels) {
        if (!predictable(body, c) || !(c.sigma > 0.0)) continue;
        Channel out{&c, {}, {}, {}};
        const std::string subject = std::string(to_string(c.kind)) + ":" + c.subject;
        const int order = subjects.emplace(subject, static_cast<int>(subjects.size())).first->second;
        for (const MeasuredSample& s : c.samples) {
            if (!std::isfinite(s.value)) continue;
            bool held = false;
            if (c.kind != ChannelKind::scalar) {
                switch (options.kind) {
                    case SplitKind::channels: held = order % 2 == 1; break;
                    case SplitKind::blocks: held = static_cast<long>(std::floor(s.t_s / options.block_s)) % 2 == 1; break;
                    case SplitKind::later: held = s.t_s > options.train_fraction * end_time_s_; break;
                }
            }
            out.t.push_back(s.t_s);
            out.value.push_back(s.value);
            out.held.push_back(held ? 1 : 0);
            (held ? n_held_ : n_train_) += 1;
        }
        if (!out.t.empty()) channels_.push_back(std::move(out));
    }
}

Score DataScorer::score(const BodyModel& body, const SimulationResult& result, bool keep_held_samples,
                        double early_end_s) const {
    Score out;
    out.status = to_string(result.status);
    out.valid = result.status != TrialStatus::unstable;
    const ModelTrack track(body, result);
    for (const Channel& c : channels_) {
        std::vector<double> model;
        if (c.channel->kind == ChannelKind::scalar) model = {track.predict_scalar(*c.channel)};
        else model = track.predict(*c.channel, data_->markers, c.t);
        double previous = std::numeric_limits<double>::quiet_NaN();  // the last held-out residual of this channel
        for (std::size_t i = 0; i < c.t.size(); ++i) {
            double r2 = kUnpredictedR2;
            double r = std::numeric_limits<double>::quiet_NaN();
            if (std::isfinite(model[i])) {
                r = (model[i] - c.value[i]) / c.channel->sigma;
                r2 = r * r;
            } else {
                ++out.unpredicted;
            }
            if (c.held[i]) {
                out.chi2_held += r2;
                ++out.n_held;
                if (keep_held_samples) out.r2_held.push_back(r2);
                if (std::isfinite(previous) && std::isfinite(r)) {
                    out.held_lag1_product += previous * r;
                    out.held_lag1_square += 0.5 * (previous * previous + r2);
                }
                previous = r;
            } else {
                previous = std::numeric_limits<double>::quiet_NaN();
                out.chi2_train += r2;
                if (early_end_s > 0.0 && c.t[i] <= early_end_s) out.chi2_train_early += r2;
                ++out.n_train;
            }
        }
    }
    return out;
}

double Score::held_autocorrelation() const {
    if (!(held_lag1_square > 0.0)) return 0.0;
    return std::clamp(held_lag1_product / held_lag1_square, 0.0, 0.999);
}

std::vector<CaseUnknown> read_case_unknowns(const nlohmann::json& case_json, const std::string& file) {
    std::vector<CaseUnknown> out;
    if (!case_json.contains("unknowns")) return out;
    const nlohmann::json& list = case_json["unknowns"];
    if (!list.is_array()) throw InputError(file, "/unknowns", "an array of unknowns {name, path, min, max}");
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string where = "/unknowns/" + std::to_string(i);
        const nlohmann::json& u = list[i];
        if (!u.is_object()) throw InputError(file, where, "an object {name, path, min, max}");
        for (const char* key : {"name", "path"})
            if (!u.contains(key) || !u[key].is_string()) throw InputError(file, where + "/" + key, "a text value (required)");
        for (const char* key : {"min", "max"})
            if (!u.contains(key) || !u[key].is_number()) throw InputError(file, where + "/" + key, "a number (required)");
        CaseUnknown unknown{u["name"].get<std::string>(), u["path"].get<std::string>(), u["min"].get<double>(),
                            u["max"].get<double>(), 0.0};
        if (!(unknown.min <= unknown.max)) throw InputError(file, where + "/max", "a maximum >= min");
        const std::optional<double> own = number_at(case_json, unknown.path);
        unknown.start = own ? std::clamp(*own, unknown.min, unknown.max) : 0.5 * (unknown.min + unknown.max);
        out.push_back(unknown);
    }
    return out;
}

nlohmann::json fitted_case_json(const FitSetup& setup, const std::vector<double>& unknowns, const Candidate* candidate,
                                const std::vector<double>& parameters) {
    nlohmann::json j = setup.case_json;
    for (std::size_t i = 0; i < setup.unknowns.size() && i < unknowns.size(); ++i)
        set_case_value(j, setup.unknowns[i].path, unknowns[i], "unknowns");
    if (!j.contains("effects")) j["effects"] = nlohmann::json::array();
    auto append = [&](const nlohmann::json& e) {
        if (e.is_array())
            for (const nlohmann::json& x : e) j["effects"].push_back(x);
        else
            j["effects"].push_back(e);
    };
    for (const nlohmann::json& e : setup.fixed_effects) append(e);
    if (candidate) append(candidate->make_effect(parameters));
    if (j["effects"].empty()) j.erase("effects");
    return j;
}

SimulationResult simulate_fit(const FitSetup& setup, const nlohmann::json& case_json, BodyModel* simulated_body) {
    const Case c = case_from_json(case_json, setup.file);
    CaseTrial trial = case_trial(c);
    trial.settings.sample_rate_hz = std::max(trial.settings.sample_rate_hz, 1.0 / trial.settings.step_s);
    trial.settings.max_time_s = setup.max_time_s;
    SimulationResult result = simulate(trial.body, trial.scene, trial.initial, trial.settings);
    if (simulated_body) *simulated_body = std::move(trial.body);
    return result;
}

Score evaluate_fit(const FitSetup& setup, const DataScorer& scorer, const std::vector<double>& unknowns,
                   const Candidate* candidate, const std::vector<double>& parameters, bool keep_held_samples,
                   double early_end_s) {
    BodyModel body;
    const SimulationResult result = simulate_fit(setup, fitted_case_json(setup, unknowns, candidate, parameters), &body);
    return scorer.score(body, result, keep_held_samples, early_end_s);
}

namespace {

// The varied values of a fit (the unknowns with a range, then the
// candidate's parameters with one) as the search's factors, and the mapping
// from a trial point back to unknowns and parameters.
struct FitProblem {
    const FitSetup* setup = nullptr;
    const Candidate* candidate = nullptr;
    std::vector<search::Factor> factors;

    FitProblem(const FitSetup& s, const Candidate* c) : setup(&s), candidate(c) {
        for (const CaseUnknown& u : s.unknowns)
            if (u.max > u.min) factors.push_back({"unknown:" + u.name, u.path, u.min, u.max, 3});
        if (c)
            for (const CandidateParameter& p : c->parameters)
                if (p.max > p.min) factors.push_back({"effect:" + p.name, p.name, p.min, p.max, 3});
    }

    // Values of a point: every factor by name, the rest as in `unknowns` and `parameters`.
    void apply(const search::TrialPoint& point, std::vector<double>& unknowns, std::vector<double>& parameters) const {
        for (const search::FactorValue& v : point.values) {
            if (v.name.rfind("unknown:", 0) == 0) {
                for (std::size_t i = 0; i < setup->unknowns.size(); ++i)
                    if ("unknown:" + setup->unknowns[i].name == v.name) unknowns[i] = v.value;
            } else if (candidate) {
                for (std::size_t i = 0; i < candidate->parameters.size(); ++i)
                    if ("effect:" + candidate->parameters[i].name == v.name) parameters[i] = v.value;
            }
        }
    }

    // The point of these values, over `of` (these factors or some of them).
    search::TrialPoint point_of(const std::vector<search::Factor>& of, const std::vector<double>& unknowns,
                                const std::vector<double>& parameters) const {
        search::TrialPoint out;
        for (const search::Factor& f : of) {
            double v = 0.0;
            for (std::size_t i = 0; i < setup->unknowns.size(); ++i)
                if ("unknown:" + setup->unknowns[i].name == f.name) v = unknowns[i];
            if (candidate)
                for (std::size_t i = 0; i < candidate->parameters.size(); ++i)
                    if ("effect:" + candidate->parameters[i].name == f.name) v = parameters[i];
            out.values.push_back({f.name, f.path, v, -1, false});
        }
        return out;
    }
};

}  // namespace

FitResult screen_fit(const FitSetup& setup, const DataScorer& scorer, const Candidate* candidate,
                     const std::vector<double>& unknown_start, const FitOptions& options) {
    FitResult out;
    out.unknowns = unknown_start;
    if (candidate)
        for (const CandidateParameter& p : candidate->parameters) out.parameters.push_back(p.start);
    if (!candidate || candidate->parameters.empty()) return out;
    const FitProblem problem(setup, candidate);
    std::vector<search::Factor> screened;
    for (const search::Factor& f : problem.factors)
        if (f.name.rfind("effect:", 0) == 0) screened.push_back(f);
    const double focus = candidate->focus_end_s;
    auto objective = [&](const Score& s) { return focus > 0.0 ? s.chi2_train_early : s.chi2_train; };
    // The start first: a screen point must beat it to move the start.
    out.score = evaluate_fit(setup, scorer, out.unknowns, candidate, out.parameters, true, focus);
    out.simulations = 1;
    out.screened = true;
    double best = out.score.valid ? objective(out.score) : std::numeric_limits<double>::infinity();
    search::Design design;
    if (screened.size() == 1) {
        screened.front().levels = std::max(2, options.screen_levels);
        design = search::full_factorial(screened);
    } else if (!screened.empty()) {
        design = search::sobol(screened, options.screen_points_per_parameter * static_cast<int>(screened.size()));
    }
    const std::vector<double> start_parameters = out.parameters;
    for (const search::TrialPoint& point : design.points) {
        std::vector<double> unknowns = out.unknowns, parameters = start_parameters;
        problem.apply(point, unknowns, parameters);
        ++out.simulations;
        Score s = evaluate_fit(setup, scorer, unknowns, candidate, parameters, true, focus);
        if (s.valid && objective(s) < best) {
            best = objective(s);
            out.parameters = parameters;
            out.score = std::move(s);
        }
    }
    // The polish: a short local search in the effect's parameters alone
    // from the screen's best, the unknowns still held. The screen's grid
    // is coarse: a knee spring of 0.6 N m/deg on seed 001's subject 1 lies
    // between its levels 0 and 2.5, both worse than none, and the screen
    // alone left it at "no effect" (measured).
    if (!screened.empty()) {
        const search::TrialPoint from = problem.point_of(screened, out.unknowns, out.parameters);
        const std::vector<double> polish_start = out.parameters;
        const search::TrialEvaluator evaluator = [&](const search::TrialPoint& point) {
            std::vector<double> unknowns = out.unknowns, parameters = polish_start;
            problem.apply(point, unknowns, parameters);
            ++out.simulations;
            Score s = evaluate_fit(setup, scorer, unknowns, candidate, parameters, true, focus);
            search::TrialOutcome outcome;
            outcome.status = s.valid ? search::kStatusOk : s.status;
            outcome.objective = s.valid ? objective(s) : kInvalidObjective;
            if (s.valid && objective(s) < best) {  // sequential: threads = 1
                best = objective(s);
                out.parameters = parameters;
                out.score = std::move(s);
            }
            return outcome;
        };
        search::RefineOptions polish;
        polish.algorithm = "LN_SBPLX";
        polish.max_evals = std::max(options.polish_min_evaluations,
                                    options.polish_evaluations_per_parameter * static_cast<int>(screened.size()));
        polish.xtol_abs = options.xtol;
        polish.ftol_rel = 1e-9;
        polish.initial_step = options.initial_step;
        polish.penalty = kInvalidObjective;
        polish.threads = 1;
        search::refine(screened, {}, {from}, evaluator, polish);
    }
    out.nlopt_status = "screened only";
    return out;
}

FitResult refine_fit(const FitSetup& setup, const DataScorer& scorer, const Candidate* candidate, const FitResult& from,
                     const FitOptions& options) {
    FitResult out = from;
    out.screened = false;
    out.nlopt_status = "not run";
    const FitProblem problem(setup, candidate);
    std::atomic<int> simulations{0};
    if (!problem.factors.empty()) {
        const double focus = candidate ? candidate->focus_end_s : -1.0;
        bool early = focus > 0.0;  // the objective: the early training chi2, then all of it
        auto objective = [&](const Score& s) { return early ? s.chi2_train_early : s.chi2_train; };
        const search::TrialEvaluator evaluator = [&](const search::TrialPoint& point) {
            std::vector<double> unknowns = out.unknowns, parameters = out.parameters;
            problem.apply(point, unknowns, parameters);
            ++simulations;
            const Score s = evaluate_fit(setup, scorer, unknowns, candidate, parameters, false, focus);
            search::TrialOutcome outcome;
            outcome.status = s.valid ? search::kStatusOk : s.status;
            outcome.objective = s.valid ? objective(s) : kInvalidObjective;
            return outcome;
        };
        search::RefineOptions refine_options;
        // BOBYQA needs two or more dimensions; the subplex method does one.
        refine_options.algorithm = problem.factors.size() >= 2 ? "LN_BOBYQA" : "LN_SBPLX";
        refine_options.max_evals = std::max(options.min_evaluations,
                                            options.evaluations_per_parameter * static_cast<int>(problem.factors.size()));
        refine_options.xtol_abs = options.xtol;
        refine_options.ftol_rel = 1e-9;
        refine_options.initial_step = options.initial_step;
        refine_options.penalty = kInvalidObjective;
        refine_options.threads = 1;
        const search::TrialPoint start = problem.point_of(problem.factors, out.unknowns, out.parameters);
        const search::RefineResult refined = search::refine(problem.factors, {}, {start}, evaluator, refine_options);
        if (!refined.starts.empty()) {
            const search::StartResult& best = refined.starts.front();
            out.nlopt_status = best.result_code;
            if (std::isfinite(best.best_objective)) problem.apply(best.best_point, out.unknowns, out.parameters);
        }
        if (early) {
            // Then the whole record, from the early fit, in small steps.
            early = false;
            refine_options.initial_step = 0.25 * options.initial_step;
            const search::TrialPoint from = problem.point_of(problem.factors, out.unknowns, out.parameters);
            const search::RefineResult full = search::refine(problem.factors, {}, {from}, evaluator, refine_options);
            if (!full.starts.empty() && std::isfinite(full.starts.front().best_objective)) {
                out.nlopt_status = full.starts.front().result_code;
                problem.apply(full.starts.front().best_point, out.unknowns, out.parameters);
            }
        }
    }
    ++simulations;
    out.score = evaluate_fit(setup, scorer, out.unknowns, candidate, out.parameters, true);
    out.simulations = from.simulations + simulations;
    return out;
}

FitResult fit(const FitSetup& setup, const DataScorer& scorer, const Candidate* candidate,
              const std::vector<double>& unknown_start, const FitOptions& options) {
    return refine_fit(setup, scorer, candidate, screen_fit(setup, scorer, candidate, unknown_start, options), options);
}

}  // namespace fallrecon::diagnose
