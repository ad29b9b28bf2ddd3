// The hard stops as one-sided rows of the contacts' solve
// (simulation.stop_rows, engine/sim/fall_stop_rows.cpp): the stop must still
// hold, stay stable at violent entries, never add energy, and give the
// same head force at h and h/2 on the validation fall whose knees land in
// their stops (the first version of these rows blew up there).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "fallrecon/effects.hpp"
#include "fallrecon/simulation.hpp"
#include "scene/case_json.hpp"
#include "test_bodies.hpp"

namespace fallrecon {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(StopRows, JointDrivenPastItsRangeOvershootsAtMostThreeDegrees) {
    const SimulationResult r = test::pendulum_shoved_into_its_stop(true);
    ASSERT_NE(r.status, TrialStatus::unstable) << r.status_reason;
    EXPECT_EQ(r.settings.at("stop_rows"), 1.0);
    EXPECT_GT(r.settings.at("solver.stop_rows_solved"), 0.0);
    EXPECT_EQ(test::pendulum_shoved_into_its_stop(false).settings.at("solver.stop_rows_solved"), 0.0);
    const double worst = test::largest_pendulum_angle(r), upper = test::kShovedStopUpperDeg * kDeg;
    std::printf("MEASURED overshoot with stop rows: %.2f deg\n", (worst - upper) / kDeg);
    EXPECT_GT(worst, upper);  // it did reach the stop
    EXPECT_LE(worst - upper, 3.0 * kDeg);
}

TEST(StopRows, EnergyNeverIncreasesWithDampingContactsLimits) {
    const SimulationResult r = test::tumbling_chain_drop(true);
    ASSERT_NE(r.status, TrialStatus::unstable) << r.status_reason;
    std::printf("MEASURED stop rows solved: %.0f\n", r.settings.at("solver.stop_rows_solved"));
    EXPECT_GT(r.settings.at("solver.stop_rows_solved"), 0.0);  // the stops did act
    const double growth = test::largest_energy_growth(r);
    std::printf("MEASURED largest energy growth with stop rows: %.3f J\n", growth);
    EXPECT_LT(growth, 0.5);  // the tolerance of the formula's test
}

// Validation scenario 3 (seed 003 Table 4: the dummy kneels and falls
// forward): the knees land at 0.74 s with the knee, hip and lumbar DOFs in
// their stops, and the rigid thoracic spine is a 10,000 N m/deg spring.
SimulationResult kneeling_fall(double step_s) {
    char step[64];
    std::snprintf(step, sizeof step, "simulation.step_s=%.17g", step_s);
    const Case c = load_case(std::string(FALLRECON_SOURCE_DIR) + "/cases/validation/scenario3.json",
                             {"simulation.stop_rows=true", step});
    const CaseTrial trial = case_trial(c);  // with its effects (head skin, locked spine, prescribed kneeling)
    return simulate(trial.body, trial.scene, trial.initial, trial.settings);
}

TEST(StopRows, KneelingFallIsStableAndItsHeadForceDoesNotDependOnTheStep) {
    const SimulationResult coarse = kneeling_fall(1.0 / 240.0);
    const SimulationResult half = kneeling_fall(1.0 / 480.0);
    ASSERT_EQ(coarse.status, TrialStatus::ok) << coarse.status_reason;
    ASSERT_EQ(half.status, TrialStatus::ok) << half.status_reason;
    std::printf("MEASURED kneeling fall head peak with stop rows: h %.0f N, h/2 %.0f N\n", coarse.head_peak_force_N,
                half.head_peak_force_N);
    ASSERT_GT(half.head_peak_force_N, 1000.0);
    EXPECT_GT(coarse.settings.at("solver.stop_rows_solved"), 0.0);
    EXPECT_LT(std::abs(coarse.head_peak_force_N - half.head_peak_force_N) / half.head_peak_force_N, 0.05);
}

}  // namespace
}  // namespace fallrecon
