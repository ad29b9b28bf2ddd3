// The reconstruction against the analytic fake engine (fake_fall.hpp).

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "reconstruct_test_support.hpp"
#include "search/reconstruct/reconstruction_json.hpp"
#include "scene/overrides.hpp"
#include "search/results_file.hpp"
#include "search/trial_outcome.hpp"

namespace fallrecon::reconstruct {
namespace {

using testing::Truth;

Reconstruction run(const PreparedCase& p, int threads, const std::string& dir = "", bool resume = false,
                   SimulateFunction simulate = testing::fake_fall) {
    ReconstructOptions options;
    options.threads = threads;
    options.output_dir = dir;
    options.resume = resume;
    return reconstruct(p.spec, evaluator_factory(p, simulate), options);
}

const HypothesisResult& hypothesis(const Reconstruction& r, const std::string& name) {
    for (const HypothesisResult& h : r.hypotheses)
        if (h.name == name) return h;
    throw std::runtime_error("no hypothesis " + name);
}

double grid_step(const search::Factor& f) { return (f.max - f.min) / (f.levels - 1); }

TEST(ReconstructFake, RecoversAnOffGridTruth) {
    const Truth truth;
    const PreparedCase p = testing::prepared(testing::truth_case());
    const Reconstruction r = run(p, 2);
    ASSERT_EQ(r.search.stages.size(), 2u);

    // Before refinement: the last stage's best within one grid step of the truth.
    const search::StageSummary& sweep = r.search.stages.back();
    ASSERT_TRUE(sweep.best.has_value());
    const std::map<std::string, double> truth_values = {{"x", truth.x}, {"y", truth.y}, {"theta", truth.theta}, {"v", truth.v}};
    for (const search::Factor& f : sweep.design.factors) {
        const double found = search::value_of(sweep.best->point, f.name);
        EXPECT_LE(std::abs(found - truth_values.at(f.name)), grid_step(f) + 1e-9) << f.name;
    }
    // The truth is off the grid, so the grid cannot reach it exactly.
    EXPECT_GT(sweep.best->outcome.objective, 1e-3);

    // After refinement: objective < 0.05 m and every unknown close.
    ASSERT_TRUE(r.best.has_value());
    EXPECT_LT(r.best->outcome.objective, 0.05);
    EXPECT_TRUE(r.best->origin == "refine" || r.best->origin.rfind("hypothesis:", 0) == 0) << r.best->origin;
    const auto values = unknown_values(r.best->point);
    EXPECT_NEAR(values.at("x"), truth.x, 0.02);
    EXPECT_NEAR(values.at("y"), truth.y, 0.02);
    EXPECT_NEAR(values.at("theta"), truth.theta, 1.0);
    EXPECT_NEAR(values.at("v"), truth.v, 0.1);
    EXPECT_EQ(r.best->outcome.per_segment.size(), 3u);
    EXPECT_NE(r.nlopt_status, "not run");
    EXPECT_EQ(r.evaluations, 243 + 625 + static_cast<int>(r.search.refine->starts[0].evaluations +
                                                         r.search.refine->starts[1].evaluations) +
                                 hypothesis(r, "fell unaided").evaluations + hypothesis(r, "pushed").evaluations +
                                 hypothesis(r, "jumped").evaluations);
}

TEST(ReconstructFake, BestIsTheBestOfEveryEvaluatedCondition) {
    const Reconstruction r = run(testing::prepared(testing::truth_case()), 2);
    ASSERT_TRUE(r.best.has_value());
    for (const search::StageSummary& s : r.search.stages)
        if (s.best) EXPECT_LE(r.best->outcome.objective, s.best->outcome.objective) << s.name;
    bool some_hypothesis_refined = false;
    for (const HypothesisResult& h : r.hypotheses) {
        if (h.has_fix || !h.best) continue;
        EXPECT_LE(r.best->outcome.objective, h.best_objective) << h.name;
        some_hypothesis_refined = some_hypothesis_refined || h.evaluations > 0;
    }
    EXPECT_TRUE(some_hypothesis_refined);
    // A hypothesis with a fix changes the case: its fits are not conditions of the case's unknowns.
    EXPECT_EQ(r.best->origin.find("jumped"), std::string::npos);
}

// The fake ignores the step, except for this variant of it: at a step below
// the case's, every segment ends 0.5 m further along x.
SimulationResult step_sensitive_fall(const BodyModel& body, const Scene& scene, const InitialConditions& initial,
                                     const SimulationSettings& settings) {
    SimulationResult r = testing::fake_fall(body, scene, initial, settings);
    if (settings.step_s < SimulationSettings{}.step_s * 0.75)
        for (SegmentState& s : r.final_segments) s.com_m.x() += 0.5;
    return r;
}

TEST(ReconstructFake, NumericalChecksReportTheBestAndEveryVerdictUnderAFinerResolution) {
    const PreparedCase p = testing::prepared(testing::truth_case());
    ReconstructOptions options;
    options.threads = 2;
    options.numerical_variants = resolution_variants(p.c.settings.step_s, p.c.settings.solver_iterations);
    ASSERT_EQ(options.numerical_variants.size(), 3u);
    EXPECT_EQ(options.numerical_variants[0].path, "simulation.step_s");
    EXPECT_DOUBLE_EQ(options.numerical_variants[0].value, 0.5 * p.c.settings.step_s);
    EXPECT_EQ(options.numerical_variants[2].name, "resolved contacts");
    EXPECT_EQ(options.numerical_variants[2].path, "simulation.contact_resolution");
    EXPECT_DOUBLE_EQ(options.numerical_variants[2].value, 0.05);
    // A case that resolves its contacts already is checked at twice that resolution.
    const NumericalVariant finer = resolution_variants(0.004, 20, 0.02)[2];
    EXPECT_EQ(finer.name, "contacts twice as finely resolved");
    EXPECT_DOUBLE_EQ(finer.value, 0.01);
    EXPECT_DOUBLE_EQ(resolution_variants(0.004, 20, 0.2)[2].value, 0.05);
    for (NumericalVariant& nudge : nudge_variants(p.spec.unknowns, 2)) options.numerical_variants.push_back(nudge);

    // An engine whose answer does not depend on the resolution and is smooth in
    // its inputs: no change beyond the nudge itself, every verdict robust.
    const Reconstruction steady = reconstruct(p.spec, evaluator_factory(p, testing::fake_fall), options);
    ASSERT_TRUE(steady.best.has_value());
    ASSERT_EQ(steady.numerical_checks.size(), 5u);
    for (const NumericalCheck& c : steady.numerical_checks) {
        EXPECT_EQ(c.outcome.status, "ok");
        EXPECT_LT(std::abs(c.change), 1e-6) << c.variant.name;
    }
    EXPECT_EQ(steady.numerical_checks[0].change, 0.0);
    EXPECT_EQ(steady.numerical_checks[1].change, 0.0);
    EXPECT_EQ(steady.numerical_checks[2].change, 0.0);
    for (const HypothesisResult& h : steady.hypotheses) EXPECT_TRUE(h.verdict_robust) << h.name;

    // One whose answer moves at half the step: the best's change is measured, and
    // the supported hypothesis is flagged as not robust (3 segments x 0.5 m).
    const Reconstruction shaky = reconstruct(p.spec, evaluator_factory(p, step_sensitive_fall), options);
    ASSERT_TRUE(shaky.best.has_value());
    EXPECT_EQ(shaky.best->outcome.objective, steady.best->outcome.objective);
    ASSERT_EQ(shaky.numerical_checks.size(), 5u);
    EXPECT_GT(shaky.numerical_checks[0].change, 1.0);
    EXPECT_EQ(shaky.numerical_checks[1].change, 0.0);
    EXPECT_EQ(shaky.numerical_checks[2].change, 0.0);
    EXPECT_LT(std::abs(shaky.numerical_checks[3].change), 1e-6);
    EXPECT_LT(std::abs(shaky.numerical_checks[4].change), 1e-6);
    EXPECT_GT(largest_change(shaky.numerical_checks), 1.0);
    const HypothesisResult& pushed = hypothesis(shaky, "pushed");
    ASSERT_TRUE(pushed.supported);
    EXPECT_FALSE(pushed.verdict_robust);
    const nlohmann::json j = reconstruction_to_json(shaky, p.spec, RunRecord{});
    EXPECT_EQ(j["best"]["numerical_checks"].size(), 5u);
    EXPECT_EQ(j["best"]["numerical_checks"][2]["variant"], "resolved contacts");
    EXPECT_EQ(j["best"]["numerical_checks"][3]["variant"], "nudged unknowns 1");
    EXPECT_EQ(j["best"]["numerical_checks"][4]["path"], "unknowns");
    EXPECT_EQ(j["best"]["numerical_checks"][4]["nudge_offsets"].size(), 5u);
    // The summary gives the nudges as one range.
    EXPECT_NE(reconstruction_summary(shaky, p.spec).find("2 nudges"), std::string::npos);
    EXPECT_GT(j["best"]["largest_numerical_change_m"].get<double>(), 1.0);
    EXPECT_NE(reconstruction_summary(shaky, p.spec).find("NOT ROBUST"), std::string::npos);
}

// An engine whose answer moves when the contacts keep one point per pair.
SimulationResult point_count_sensitive_fall(const BodyModel& body, const Scene& scene, const InitialConditions& initial,
                                            const SimulationSettings& settings) {
    SimulationResult r = testing::fake_fall(body, scene, initial, settings);
    if (settings.single_point_contacts)
        for (SegmentState& s : r.final_segments) s.com_m.y() += 0.25;
    return r;
}

// Reconstructs the truth case with the one check `variant` on an engine
// whose answer moves under it, expects the check to have run and to have
// moved the objective by more than `moved_m`, and returns the JSON record.
template <class Fall>
nlohmann::json switch_check_record(const NumericalVariant& variant, Fall fall, double moved_m) {
    const PreparedCase p = testing::prepared(testing::truth_case());
    ReconstructOptions options;
    options.threads = 2;
    options.numerical_variants = {variant};
    const Reconstruction r = reconstruct(p.spec, evaluator_factory(p, fall), options);
    EXPECT_TRUE(r.best.has_value());
    EXPECT_EQ(r.numerical_checks.size(), 1u);
    if (!r.best || r.numerical_checks.size() != 1u) return {};
    EXPECT_EQ(r.numerical_checks[0].outcome.status, "ok") << r.numerical_checks[0].outcome.message;
    EXPECT_GT(r.numerical_checks[0].change, moved_m);
    const nlohmann::json j = reconstruction_to_json(r, p.spec, RunRecord{});
    EXPECT_EQ(j["best"]["numerical_checks"][0]["path"], variant.path);
    return j;
}

// The contact-point check sets the case's boolean switch (the search's
// values are numbers) to the model the case does not use, and its change is
// measured like any other check's.
TEST(ReconstructFake, ContactPointCheckSwitchesTheCasesContactPointModel) {
    const NumericalVariant to_single = contact_points_variant(false);
    EXPECT_EQ(to_single.name, "one contact point per pair");
    EXPECT_EQ(to_single.path, "simulation.single_point_contacts");
    EXPECT_EQ(to_single.value, 1.0);
    const NumericalVariant to_manifold = contact_points_variant(true);
    EXPECT_EQ(to_manifold.name, "the manifold's contact points");
    EXPECT_EQ(to_manifold.value, 0.0);
    EXPECT_EQ(case_value_from_number("simulation.single_point_contacts", 1.0), nlohmann::json(true));
    EXPECT_EQ(case_value_from_number("simulation.single_point_contacts", 0.0), nlohmann::json(false));
    EXPECT_EQ(case_value_from_number("simulation.step_s", 0.002), nlohmann::json(0.002));
    EXPECT_EQ(case_value_from_number("unknowns", 1e-9), nlohmann::json(1e-9));  // no schema below: as given

    // Every objective segment moved 0.25 m sideways.
    const nlohmann::json j = switch_check_record(to_single, point_count_sensitive_fall, 0.25);
    EXPECT_EQ(j["best"]["numerical_checks"][0]["variant"], "one contact point per pair");
    EXPECT_EQ(j["best"]["numerical_checks"][0]["path"], "simulation.single_point_contacts");
}

// An engine whose answer moves when the hard stops are rigid limits.
SimulationResult stop_model_sensitive_fall(const BodyModel& body, const Scene& scene, const InitialConditions& initial,
                                           const SimulationSettings& settings) {
    SimulationResult r = testing::fake_fall(body, scene, initial, settings);
    if (settings.rigid_stops)
        for (SegmentState& s : r.final_segments) s.com_m.x() -= 0.3;
    return r;
}

TEST(ReconstructFake, StopModelCheckSwitchesTheCasesStopModel) {
    for (const bool stop_rows : {false, true}) {
        const NumericalVariant to_rigid = stop_model_variant(stop_rows, false);
        EXPECT_EQ(to_rigid.name, "the hard stops as rigid limits");
        EXPECT_EQ(to_rigid.path, "simulation.rigid_stops");
        EXPECT_EQ(to_rigid.value, 1.0);
    }
    const NumericalVariant to_formula = stop_model_variant(false, true);
    EXPECT_EQ(to_formula.name, "the stop law by the per-DOF formula");
    EXPECT_EQ(to_formula.value, 0.0);
    const NumericalVariant to_rows = stop_model_variant(true, true);
    EXPECT_EQ(to_rows.name, "the stop law as solver rows");
    EXPECT_EQ(to_rows.value, 0.0);
    EXPECT_EQ(case_value_from_number("simulation.rigid_stops", 1.0), nlohmann::json(true));

    // Every objective segment moved 0.3 m.
    const nlohmann::json j = switch_check_record(stop_model_variant(false, false), stop_model_sensitive_fall, 0.3);
    EXPECT_EQ(j["best"]["numerical_checks"][0]["path"], "simulation.rigid_stops");
}

// An engine whose answer moves with midpoint steps.
SimulationResult integrator_sensitive_fall(const BodyModel& body, const Scene& scene, const InitialConditions& initial,
                                           const SimulationSettings& settings) {
    SimulationResult r = testing::fake_fall(body, scene, initial, settings);
    if (settings.integrator == Integrator::midpoint)
        for (SegmentState& s : r.final_segments) s.com_m.y() -= 0.2;
    return r;
}

// The integrator is a name in the case, the search's values are numbers:
// the check's number is the name's index, and the case gets the name.
TEST(ReconstructFake, IntegratorCheckSwitchesTheCasesIntegrator) {
    const NumericalVariant to_midpoint = integrator_variant(Integrator::semi_implicit_euler);
    EXPECT_EQ(to_midpoint.name, "midpoint steps");
    EXPECT_EQ(to_midpoint.path, "simulation.integrator");
    EXPECT_EQ(case_value_from_number(to_midpoint.path, to_midpoint.value), nlohmann::json("midpoint"));
    const NumericalVariant to_euler = integrator_variant(Integrator::midpoint);
    EXPECT_EQ(to_euler.name, "semi-implicit Euler steps");
    EXPECT_EQ(case_value_from_number(to_euler.path, to_euler.value), nlohmann::json("semi_implicit_euler"));
    // A number that names nothing stays a number (and the case rejects it).
    EXPECT_EQ(case_value_from_number("simulation.integrator", 2.0), nlohmann::json(2.0));
    EXPECT_EQ(case_value_from_number("simulation.integrator", 0.5), nlohmann::json(0.5));

    // Every objective segment moved 0.2 m sideways.
    const nlohmann::json j = switch_check_record(to_midpoint, integrator_sensitive_fall, 0.2);
    EXPECT_EQ(j["best"]["numerical_checks"][0]["variant"], "midpoint steps");
}

TEST(ReconstructFake, NudgeVariantMovesEveryVariedUnknownInsideItsRange) {
    const PreparedCase p = testing::prepared(testing::truth_case());
    std::vector<Unknown> unknowns = p.spec.unknowns;
    unknowns[4].min = unknowns[4].max = 2.0;  // omega held: not nudged
    const NumericalVariant nudge = nudge_variant(unknowns, 1e-6);
    EXPECT_EQ(nudge.path, "unknowns");
    ASSERT_EQ(nudge.nudges.size(), 4u);
    search::TrialPoint point;
    point.values = {{"x", "initial.x", 1.0, -1, false},             // at its max: moved down
                    {"y", "initial.y", 0.0, -1, false},
                    {"theta", "initial.heading_deg", 5.0, -1, false},
                    {"omega", "initial.angular_velocity_deg_s.2", 2.0, -1, true}};
    const search::TrialPoint moved = with_variant(point, nudge);
    ASSERT_EQ(moved.values.size(), point.values.size());
    EXPECT_DOUBLE_EQ(moved.values[0].value, 1.0 - 1e-6 * 1.0);
    EXPECT_DOUBLE_EQ(moved.values[1].value, 1e-6 * 0.4);
    EXPECT_DOUBLE_EQ(moved.values[2].value, 5.0 + 1e-6 * 60.0);
    EXPECT_EQ(moved.values[3].value, 2.0);
    // Four nudges: all up, all down, alternating from up, alternating from down.
    const std::vector<NumericalVariant> four = nudge_variants(p.spec.unknowns, 4, 1e-6);
    ASSERT_EQ(four.size(), 4u);
    const double expected_sign[4][5] = {{1, 1, 1, 1, 1}, {-1, -1, -1, -1, -1}, {1, -1, 1, -1, 1}, {-1, 1, -1, 1, -1}};
    for (int k = 0; k < 4; ++k) {
        EXPECT_EQ(four[k].name, "nudged unknowns " + std::to_string(k + 1));
        ASSERT_EQ(four[k].nudges.size(), 5u);
        for (int u = 0; u < 5; ++u)
            EXPECT_DOUBLE_EQ(four[k].nudges[u].offset,
                             expected_sign[k][u] * 1e-6 * (p.spec.unknowns[u].max - p.spec.unknowns[u].min))
                << k << " " << u;
    }
    // Down from the minimum is outside the range: that unknown moves up instead.
    search::TrialPoint at_min;
    at_min.values = {{"x", "initial.x", 0.0, -1, false}};
    EXPECT_DOUBLE_EQ(with_variant(at_min, four[1]).values[0].value, 1e-6);
    // A resolution variant appends its setting instead.
    const search::TrialPoint half = with_variant(point, resolution_variants(0.004, 20)[0]);
    ASSERT_EQ(half.values.size(), point.values.size() + 1);
    EXPECT_EQ(half.values.back().path, "simulation.step_s");
    // A case that resolves its contacts halves the resolution with the step:
    // a loaded contact's substep is r / rate, so h/2 at the same r would
    // share it.
    const search::TrialPoint both = with_variant(point, resolution_variants(0.004, 20, 0.05)[0]);
    ASSERT_EQ(both.values.size(), point.values.size() + 2);
    EXPECT_EQ(both.values[point.values.size()].path, "simulation.step_s");
    EXPECT_DOUBLE_EQ(both.values[point.values.size()].value, 0.002);
    EXPECT_EQ(both.values.back().path, "simulation.contact_resolution");
    EXPECT_DOUBLE_EQ(both.values.back().value, 0.025);
}

// Like the engine on a multi-contact fall: the answer jumps by up to 0.4 m per
// segment with the last bits of the position, whatever the step.
SimulationResult noise_sensitive_fall(const BodyModel& body, const Scene& scene, const InitialConditions& initial,
                                      const SimulationSettings& settings) {
    SimulationResult r = testing::fake_fall(body, scene, initial, settings);
    const double jitter = std::fmod(std::abs(initial.x_m) * 1.2345e11, 1.0);
    for (SegmentState& s : r.final_segments) s.com_m.x() += 0.4 * jitter;
    return r;
}

TEST(ReconstructFake, NudgeCheckMeasuresAnAnswerThatTheLastBitsDecide) {
    const PreparedCase p = testing::prepared(testing::truth_case());
    ReconstructOptions options;
    options.threads = 2;
    options.numerical_variants = nudge_variants(p.spec.unknowns, 1);
    const Reconstruction r = reconstruct(p.spec, evaluator_factory(p, noise_sensitive_fall), options);
    ASSERT_TRUE(r.best.has_value());
    ASSERT_EQ(r.numerical_checks.size(), 1u);
    EXPECT_EQ(r.numerical_checks[0].outcome.status, "ok");
    // 1e-9 of x's 1 m range moves the jitter by 123.45 of its periods: the
    // objective changes by far more than a nudge could in a smooth answer.
    EXPECT_GT(std::abs(r.numerical_checks[0].change), 1e-3);
}

TEST(ReconstructFake, ScreeningDropsTheFactorWithoutEffect) {
    const Reconstruction r = run(testing::prepared(testing::truth_case()), 1);
    const search::StageSummary& screen = r.search.stages.front();
    ASSERT_TRUE(screen.screening.has_value());
    ASSERT_EQ(screen.dropped.size(), 1u);
    EXPECT_EQ(screen.dropped[0].name, "omega");
    for (const search::MainEffect& e : screen.screening->effects) {
        // Every factor of the 3^5 screen has its 2 x 81 neighbour pairs (no
        // trial of the fake fails); omega moves nothing either way.
        EXPECT_EQ(e.elementary_pairs, 162) << e.name;
        if (e.name == "omega") EXPECT_DOUBLE_EQ(e.range, 0.0);
        if (e.name == "omega") EXPECT_DOUBLE_EQ(e.elementary_effect, 0.0);
        if (e.name == "theta") EXPECT_GT(e.relative_range, 0.02);
        if (e.name == "theta") EXPECT_GT(e.relative_elementary_effect, 0.02);
    }
    EXPECT_EQ(r.search.stages.back().design.factors.size(), 4u);
}

TEST(ReconstructFake, HypothesesUnaidedFailsPushedSucceeds) {
    const Reconstruction r = run(testing::prepared(testing::truth_case()), 2);
    const HypothesisResult& unaided = hypothesis(r, "fell unaided");
    const HypothesisResult& pushed = hypothesis(r, "pushed");
    const HypothesisResult& jumped = hypothesis(r, "jumped");
    EXPECT_FALSE(unaided.supported);
    EXPECT_GT(unaided.best_objective, 10 * r.consistent.tolerance_m);
    EXPECT_GT(unaided.candidates, 0);
    EXPECT_TRUE(pushed.supported);
    EXPECT_LE(pushed.best_objective, r.consistent.tolerance_m);
    ASSERT_TRUE(pushed.best.has_value());
    const double v = unknown_values(pushed.best->point).at("v");
    EXPECT_GE(v, -6.0);
    EXPECT_LE(v, -0.5);
    // The fake ignores the take-off velocity: jumping is a slow push, which fails.
    EXPECT_TRUE(jumped.has_fix);
    EXPECT_EQ(jumped.candidates, 0);
    EXPECT_EQ(jumped.design_trials, 81);  // x, y, theta, v (within its restriction) at 3 levels; omega dropped
    EXPECT_FALSE(jumped.supported);

    // The consistent set holds the truth's neighbourhood and nothing unaided.
    ASSERT_GT(r.consistent.trials, 0);
    ASSERT_EQ(r.consistent.ranges.size(), 5u);
    for (const UnknownRange& u : r.consistent.ranges)
        if (u.name == "v") {
            EXPECT_LE(u.min, -4.3 + 0.1);
            EXPECT_GE(u.max, -4.3 - 0.1);
            EXPECT_LT(u.max, -0.5);
        }
}

nlohmann::json comparable(const Reconstruction& r, const PreparedCase& p) {
    nlohmann::json j = reconstruction_to_json(r, p.spec, RunRecord{});
    // How the work was done (timing, threads, what was read back) may differ; the results may not.
    for (const char* key : {"wall_time_s", "threads", "evaluations", "resumed"}) j.erase(key);
    for (nlohmann::json& s : j["stages"])
        for (const char* key : {"results_file", "evaluated", "resumed"}) s.erase(key);
    for (nlohmann::json& h : j["hypotheses"]) h.erase("evaluations");
    return j;
}

TEST(ReconstructFake, IdenticalForOneAndTwoThreads) {
    const PreparedCase p = testing::prepared(testing::truth_case());
    const nlohmann::json one = comparable(run(p, 1), p);
    const nlohmann::json two = comparable(run(p, 2), p);
    EXPECT_EQ(one.dump(), two.dump());
}

TEST(ReconstructFake, ResumeAfterAKillGivesTheSameResultAndRecomputesNothing) {
    const PreparedCase p = testing::prepared(testing::truth_case());
    const std::string whole_dir = testing::fresh_dir("whole");
    const Reconstruction whole = run(p, 1, whole_dir);

    // Kill (AbortRun) during the refinement, after both design stages.
    const std::string dir = testing::fresh_dir("killed");
    const int kill_at = 243 + 625 + 40;
    auto calls = std::make_shared<std::atomic<int>>(0);
    const SimulateFunction killing = [calls, kill_at](const BodyModel& b, const Scene& s, const InitialConditions& i,
                                                      const SimulationSettings& st) {
        if (calls->fetch_add(1) + 1 == kill_at) throw search::AbortRun("killed");
        return testing::fake_fall(b, s, i, st);
    };
    EXPECT_THROW(run(p, 1, dir, false, killing), search::AbortRun);

    const Reconstruction resumed = run(p, 1, dir, true);
    // At most what was left: the refinement's logged points come from the log
    // (also when NLopt asks for one of them again).
    EXPECT_LE(resumed.evaluations, whole.evaluations - (kill_at - 1));
    EXPECT_GE(resumed.resumed, kill_at - 1);
    EXPECT_EQ(comparable(resumed, p).dump(), comparable(whole, p).dump());
    // A resume right after a complete run recomputes nothing at all.
    const Reconstruction again = run(p, 1, dir, true);
    EXPECT_EQ(again.evaluations, 0);
}

// A hypothesis with a fix simulates another case: on --resume the case's
// own log must not answer its points. The case's refine log is given an
// entry (objective 0) at the fixed hypothesis' best point; a shared cache
// would hand that to the hypothesis.
TEST(ReconstructFake, ResumeKeepsAFixedHypothesisApartFromTheCasesLog) {
    const PreparedCase p = testing::prepared(testing::truth_case());
    const std::string dir = testing::fresh_dir("fixed-apart");
    const Reconstruction whole = run(p, 1, dir);
    const HypothesisResult& jumped = hypothesis(whole, "jumped");
    ASSERT_TRUE(jumped.has_fix);
    ASSERT_TRUE(jumped.best.has_value());
    ASSERT_GT(jumped.best_objective, 0.0);
    search::TrialOutcome planted;
    planted.objective = 0.0;
    planted.status = search::kStatusOk;
    {
        std::ofstream log(std::filesystem::path(dir) / "refine.jsonl", std::ios::app);
        log << search::trial_line(search::TrialRecord{jumped.best->point, planted}) << "\n";
    }
    const Reconstruction resumed = run(p, 1, dir, true);
    EXPECT_EQ(hypothesis(resumed, "jumped").best_objective, jumped.best_objective);
    EXPECT_EQ(comparable(resumed, p).dump(), comparable(whole, p).dump());
    EXPECT_EQ(resumed.evaluations, 0);  // everything else still comes from the logs
}

TEST(ReconstructFake, KillDuringTheFirstStageResumes) {
    const PreparedCase p = testing::prepared(testing::truth_case());
    const Reconstruction whole = run(p, 2);
    const std::string dir = testing::fresh_dir("killed-early");
    auto calls = std::make_shared<std::atomic<int>>(0);
    const SimulateFunction killing = [calls](const BodyModel& b, const Scene& s, const InitialConditions& i,
                                             const SimulationSettings& st) {
        if (calls->fetch_add(1) + 1 == 100) throw search::AbortRun("killed");
        return testing::fake_fall(b, s, i, st);
    };
    EXPECT_THROW(run(p, 2, dir, false, killing), search::AbortRun);
    const Reconstruction resumed = run(p, 2, dir, true);
    EXPECT_GE(resumed.resumed, 90);
    EXPECT_EQ(comparable(resumed, p).dump(), comparable(whole, p).dump());
}

}  // namespace
}  // namespace fallrecon::reconstruct
namespace fallrecon::reconstruct {
namespace {
TEST(ReconstructFake, TheTruthScoresZero) {
    const Truth t;
    const PreparedCase p = testing::prepared(testing::truth_case());
    const search::TrialEvaluator evaluate = evaluator_factory(p, testing::fake_fall)(nlohmann::json::object());
    search::TrialPoint point;
    const std::vector<std::pair<std::string, double>> values = {{"x", t.x}, {"y", t.y}, {"theta", t.theta}, {"v", t.v}, {"omega", 0.0}};
    for (const auto& [name, value] : values) {
        const Unknown& u = *std::find_if(p.spec.unknowns.begin(), p.spec.unknowns.end(), [&](const Unknown& k) { return k.name == name; });
        point.values.push_back({name, u.path, value, -1, false});
    }
    EXPECT_NEAR(evaluate(point).objective, 0.0, 1e-9);
    point.values[1].value = t.y - 0.1;  // a rigid shift of the three OBJ2 segments
    EXPECT_NEAR(evaluate(point).objective, 0.3, 1e-9);
}
}  // namespace
}  // namespace fallrecon::reconstruct
