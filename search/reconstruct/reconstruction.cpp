#include "search/reconstruct/reconstruction.hpp"

#include <algorithm>
#include <cctype>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <thread>

#include "io/atomic_file.hpp"
#include "search/designs.hpp"
#include "search/results_file.hpp"
#include "search/reconstruct/evaluation_cache.hpp"
#include "search/run_trials.hpp"

namespace fallrecon::reconstruct {

namespace {

using search::Factor;
using search::FixedFactor;
using search::TrialPoint;

// Values within this (relative to the range) of a restriction's end count as inside it.
constexpr double kInsideSlack = 1e-9;

std::string file_safe(const std::string& name) {
    std::string out;
    for (char ch : name) out += std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' ? ch : '_';
    return out;
}

std::string in_dir(const ReconstructOptions& options, const std::string& file) {
    if (options.output_dir.empty()) return {};
    return (std::filesystem::path(options.output_dir) / file).string();
}

// Wraps the evaluator: counts real evaluations, answers logged ones from the cache.
struct Counted {
    search::TrialEvaluator evaluator;
    std::shared_ptr<std::atomic<int>> calls = std::make_shared<std::atomic<int>>(0);
    std::shared_ptr<std::atomic<int>> hits = std::make_shared<std::atomic<int>>(0);
};

Counted counted(search::TrialEvaluator inner, std::shared_ptr<const std::map<std::string, search::TrialOutcome>> cache) {
    Counted c;
    auto calls = c.calls;
    c.evaluator = cached(
        [inner = std::move(inner), calls](const TrialPoint& p) {
            calls->fetch_add(1);
            return inner(p);
        },
        std::move(cache), c.hits);
    return c;
}

void collect_search_trials(const search::SearchSummary& summary, std::vector<EvaluatedTrial>& out) {
    for (std::size_t s = 0; s < summary.stages.size(); ++s)
        for (const search::TrialRecord& r : summary.stages[s].records)
            out.push_back({r.point, r.outcome, "stage-" + std::to_string(s + 1) + "-" + summary.stages[s].name});
    if (summary.refine)
        for (const search::StartResult& start : summary.refine->starts)
            for (const search::EvaluationLogEntry& e : start.log) out.push_back({e.point, e.outcome, "refine"});
}

const EvaluatedTrial* best_of(const std::vector<EvaluatedTrial>& trials) {
    const EvaluatedTrial* best = nullptr;
    for (const EvaluatedTrial& t : trials)
        if (search::is_valid(t.outcome) && (!best || t.outcome.objective < best->outcome.objective)) best = &t;
    return best;
}

std::string refine_status(const search::RefineResult& refine) {
    if (refine.best_start < 0) return "no valid evaluation";
    return refine.starts[static_cast<std::size_t>(refine.best_start)].result_code;
}

// The hypothesis' box: restricted unknowns in their restriction, unknowns the
// screening dropped held where it held them, the others over their full range.
void hypothesis_box(const Hypothesis& h, const std::vector<Unknown>& unknowns, const std::vector<FixedFactor>& dropped,
                    HypothesisResult& result) {
    for (const Unknown& u : unknowns) {
        const auto restricted = h.restrict.find(u.name);
        const auto held = std::find_if(dropped.begin(), dropped.end(), [&](const FixedFactor& f) { return f.name == u.name; });
        if (restricted != h.restrict.end()) {
            const auto [lo, hi] = restricted->second;
            if (lo == hi) result.fixed.push_back({u.name, u.path, lo});
            else result.factors.push_back({u.name, u.path, lo, hi, 3});
        } else if (held != dropped.end()) {
            result.fixed.push_back(*held);
        } else if (u.min == u.max) {
            result.fixed.push_back({u.name, u.path, u.min});
        } else {
            result.factors.push_back({u.name, u.path, u.min, u.max, 3});
        }
    }
}

bool inside(const Hypothesis& h, const std::map<std::string, double>& values) {
    for (const auto& [name, range] : h.restrict) {
        const auto it = values.find(name);
        if (it == values.end()) return false;
        const double slack = kInsideSlack * std::max(1.0, std::abs(range.second - range.first));
        if (it->second < range.first - slack || it->second > range.second + slack) return false;
    }
    return true;
}

TrialPoint clipped_start(const TrialPoint& from, const std::vector<Factor>& factors) {
    const std::map<std::string, double> values = unknown_values(from);
    TrialPoint start;
    for (const Factor& f : factors) {
        const auto it = values.find(f.name);
        const double v = it == values.end() ? 0.5 * (f.min + f.max) : std::clamp(it->second, f.min, f.max);
        start.values.push_back({f.name, f.path, v, -1, false});
    }
    return start;
}

HypothesisResult run_hypothesis(std::size_t index, const Hypothesis& h, const ReconstructionSpec& spec,
                                const std::vector<FixedFactor>& dropped, const std::vector<EvaluatedTrial>& main_trials,
                                const search::TrialEvaluator& evaluator, const ReconstructOptions& options, int threads,
                                std::vector<EvaluatedTrial>& own_trials, int& resumed) {
    HypothesisResult result;
    result.name = h.name;
    result.description = h.description;
    result.has_fix = !h.fix.empty();
    hypothesis_box(h, spec.unknowns, dropped, result);
    const std::string stem = "hypothesis-" + std::to_string(index + 1) + "-" + file_safe(h.name);
    const std::string origin = "hypothesis:" + h.name;

    std::vector<EvaluatedTrial> candidates;
    if (!result.has_fix)
        for (const EvaluatedTrial& t : main_trials)
            if (search::is_valid(t.outcome) && inside(h, unknown_values(t.point))) candidates.push_back(t);
    result.candidates = static_cast<int>(candidates.size());

    // Its own small design when the main search says nothing about it.
    if (candidates.empty() && !result.factors.empty()) {
        const search::Design design = search::with_fixed(search::full_factorial(result.factors), result.fixed);
        search::RunOptions run{threads, in_dir(options, stem + ".jsonl"), options.resume, search::kDefaultPenalty,
                               options.progress, nullptr};
        const search::RunResult ran = search::run_trials(design, evaluator, run);
        result.design_trials = static_cast<int>(design.points.size());
        result.evaluations += ran.evaluated;
        resumed += ran.resumed;
        for (const search::TrialRecord& r : ran.records) {
            candidates.push_back({r.point, r.outcome, origin});
            own_trials.push_back(candidates.back());
        }
    }
    if (const EvaluatedTrial* best = best_of(candidates)) result.best = *best;

    if (spec.plan.refine && !result.factors.empty()) {
        search::RefineOptions refine = spec.plan.refine->options;
        refine.threads = 1;
        refine.log_path = in_dir(options, stem + "-refine.jsonl");
        // From the hypothesis' best, else from the overall best pulled into its box.
        const EvaluatedTrial* overall = best_of(main_trials);
        const TrialPoint& from = result.best ? result.best->point : overall ? overall->point : main_trials.front().point;
        const TrialPoint start = clipped_start(from, result.factors);
        const search::RefineResult refined = search::refine(result.factors, result.fixed, {start}, evaluator, refine);
        result.nlopt_status = refine_status(refined);
        for (const search::StartResult& s : refined.starts) {
            result.evaluations += s.evaluations;
            for (const search::EvaluationLogEntry& e : s.log) {
                own_trials.push_back({e.point, e.outcome, origin});
                if (search::is_valid(e.outcome) && (!result.best || e.outcome.objective < result.best->outcome.objective))
                    result.best = own_trials.back();
            }
        }
    }
    if (result.best) result.best_objective = result.best->outcome.objective;
    result.supported = result.best_objective <= spec.tolerance_m;
    return result;
}

}  // namespace

std::map<std::string, double> unknown_values(const TrialPoint& point) {
    std::map<std::string, double> values;
    for (const search::FactorValue& v : point.values) values.emplace(v.name, v.value);
    return values;
}

ConsistentSet consistent_set(const std::vector<EvaluatedTrial>& trials, const std::vector<Unknown>& unknowns,
                             double tolerance_m, const std::string& rule) {
    ConsistentSet set;
    set.tolerance_m = tolerance_m;
    set.rule = rule;
    std::map<std::string, UnknownRange> ranges;
    for (const EvaluatedTrial& t : trials) {
        if (!search::is_valid(t.outcome) || t.outcome.objective > tolerance_m) continue;
        ++set.trials;
        for (const auto& [name, value] : unknown_values(t.point)) {
            auto [it, fresh] = ranges.try_emplace(name, UnknownRange{name, value, value});
            if (!fresh) {
                it->second.min = std::min(it->second.min, value);
                it->second.max = std::max(it->second.max, value);
            }
        }
    }
    for (const Unknown& u : unknowns)
        if (const auto it = ranges.find(u.name); it != ranges.end()) set.ranges.push_back(it->second);
    return set;
}

Reconstruction reconstruct(const ReconstructionSpec& spec, const EvaluatorFactory& make_evaluator,
                           const ReconstructOptions& options) {
    const auto started = std::chrono::steady_clock::now();
    Reconstruction out;
    out.threads = options.threads > 0 ? options.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

    // Logged outcomes answer a resumed run, one cache per evaluator: a
    // hypothesis with a fix simulates another case, so the case's own log
    // must not answer its points (nor its log the case's), even where the
    // factor values coincide.
    const bool resuming = options.resume && !options.output_dir.empty();
    auto stem_of = [&](std::size_t i) { return "hypothesis-" + std::to_string(i + 1) + "-" + file_safe(spec.hypotheses[i].name); };
    std::vector<std::string> main_logs;
    if (resuming) {
        main_logs.push_back(in_dir(options, "refine.jsonl"));
        main_logs.push_back(in_dir(options, "numerical-checks.jsonl"));
        for (std::size_t i = 0; i < spec.hypotheses.size(); ++i)
            if (spec.hypotheses[i].fix.empty()) main_logs.push_back(in_dir(options, stem_of(i) + "-refine.jsonl"));
    }
    const Counted main = counted(make_evaluator(nlohmann::json::object()), read_logged_outcomes(main_logs));
    std::vector<Counted> fixed_evaluators(spec.hypotheses.size());
    for (std::size_t i = 0; i < spec.hypotheses.size(); ++i)
        if (!spec.hypotheses[i].fix.empty()) {
            std::vector<std::string> logs;
            if (resuming)
                logs = {in_dir(options, stem_of(i) + "-refine.jsonl"), in_dir(options, stem_of(i) + "-numerical-checks.jsonl")};
            fixed_evaluators[i] = counted(make_evaluator(spec.hypotheses[i].fix), read_logged_outcomes(logs));
        }

    search::SearchOptions search_options{out.threads, options.output_dir, options.resume, options.progress};
    out.search = search::run_search(spec.plan, main.evaluator, search_options);
    for (const search::StageSummary& s : out.search.stages) out.resumed += s.resumed;
    if (out.search.refine) out.nlopt_status = refine_status(*out.search.refine);

    std::vector<EvaluatedTrial> trials;
    collect_search_trials(out.search, trials);
    if (const EvaluatedTrial* best = best_of(trials)) out.best = *best;

    std::vector<FixedFactor> dropped = spec.plan.fixed;
    for (const search::StageSummary& s : out.search.stages) dropped.insert(dropped.end(), s.dropped.begin(), s.dropped.end());

    std::vector<EvaluatedTrial> consistent_pool = trials;
    int hypothesis_calls = 0;
    for (std::size_t i = 0; i < spec.hypotheses.size(); ++i) {
        const Hypothesis& h = spec.hypotheses[i];
        const Counted& evaluator = h.fix.empty() ? main : fixed_evaluators[i];
        std::vector<EvaluatedTrial> own;
        out.hypotheses.push_back(
            run_hypothesis(i, h, spec, dropped, trials, evaluator.evaluator, options, out.threads, own, out.resumed));
        // A fix changes the case, so its trials are not conditions of the case's own unknowns.
        if (h.fix.empty()) consistent_pool.insert(consistent_pool.end(), own.begin(), own.end());
    }
    // The overall best is the best condition of the case's own unknowns found
    // anywhere, a hypothesis' refinement included: reporting the staged
    // search's best while a hypothesis found a closer fit would understate
    // the fit (measured on the main job: 0.150 m against 0.119 m).
    if (const EvaluatedTrial* best = best_of(consistent_pool)) out.best = *best;
    out.consistent = consistent_set(consistent_pool, spec.unknowns, spec.tolerance_m, spec.tolerance_rule);

    // The numerical checks: a handful of simulations, logged (one file,
    // written whole) so that a resumed run answers them from the log.
    if (!options.numerical_variants.empty()) {
        std::string log;  // the case's own checks; a hypothesis with a fix has its own file
        std::vector<std::string> fixed_logs(spec.hypotheses.size());
        const auto logged_to = [&](std::string& to, const TrialPoint& point, const std::vector<NumericalCheck>& checks) {
            for (const NumericalCheck& c : checks)
                to += search::trial_line(search::TrialRecord{with_variant(point, c.variant), c.outcome}) + "\n";
        };
        if (out.best) {
            out.numerical_checks =
                check_numerics(out.best->point, out.best->outcome.objective, options.numerical_variants, main.evaluator);
            logged_to(log, out.best->point, out.numerical_checks);
        }
        for (std::size_t i = 0; i < out.hypotheses.size(); ++i) {
            HypothesisResult& h = out.hypotheses[i];
            if (!h.best) continue;
            const Counted& evaluator = h.has_fix ? fixed_evaluators[i] : main;
            h.numerical_checks =
                check_numerics(h.best->point, h.best_objective, options.numerical_variants, evaluator.evaluator);
            logged_to(h.has_fix ? fixed_logs[i] : log, h.best->point, h.numerical_checks);
            for (const NumericalCheck& c : h.numerical_checks) {
                const bool supported = search::is_valid(c.outcome) && c.outcome.objective <= spec.tolerance_m;
                h.verdict_robust = h.verdict_robust && supported == h.supported;
            }
        }
        if (!options.output_dir.empty()) {
            write_file_atomically(in_dir(options, "numerical-checks.jsonl"), log);
            for (std::size_t i = 0; i < spec.hypotheses.size(); ++i)
                if (!spec.hypotheses[i].fix.empty())
                    write_file_atomically(in_dir(options, stem_of(i) + "-numerical-checks.jsonl"), fixed_logs[i]);
        }
    }
    for (const Counted& c : fixed_evaluators) hypothesis_calls += c.calls->load(), out.resumed += c.hits->load();
    out.evaluations = main.calls->load() + hypothesis_calls;
    out.resumed += main.hits->load();
    out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return out;
}

}  // namespace fallrecon::reconstruct
