// The hard stops as one-sided rows of the contacts' solve
// (simulation.stop_rows, engine/sim/fall_stop_rows.cpp): the stop must still
// hold, stay stable at violent entries, never add energy, and give the
// same head force at h and h/2 on the validation fall whose knees land in
// their stops (the first version of these rows blew up there). The same
// for the rows as rigid limits (simulation.rigid_stops), and that their
// energy loss and a violent fall's outcome do not depend on the step.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "fallrecon/effects.hpp"
#include "fallrecon/simulation.hpp"
#include "scene/case_body.hpp"
#include "scene/case_json.hpp"
#include "test_bodies.hpp"

namespace fallrecon {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(StopRows, JointDrivenPastItsRangeOvershootsAtMostThreeDegrees) {
    const SimulationResult r = test::pendulum_shoved_into_its_stop(test::StopModel::rows);
    ASSERT_NE(r.status, TrialStatus::unstable) << r.status_reason;
    EXPECT_EQ(r.settings.at("stop_rows"), 1.0);
    EXPECT_GT(r.settings.at("solver.stop_rows_solved"), 0.0);
    EXPECT_EQ(test::pendulum_shoved_into_its_stop(test::StopModel::formula).settings.at("solver.stop_rows_solved"), 0.0);
    const double worst = test::largest_pendulum_angle(r), upper = test::kShovedStopUpperDeg * kDeg;
    std::printf("MEASURED overshoot with stop rows: %.2f deg\n", (worst - upper) / kDeg);
    EXPECT_GT(worst, upper);  // it did reach the stop
    EXPECT_LE(worst - upper, 3.0 * kDeg);
}

TEST(StopRows, EnergyNeverIncreasesWithDampingContactsLimits) {
    const SimulationResult r = test::tumbling_chain_drop(test::StopModel::rows);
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
    const Case c = load_case(std::string(FALLRECON_SOURCE_DIR) + "/cases/validation/scenario3.json",
                             {"simulation.stop_rows=true", "simulation.step_s=" + test::exact(step_s)});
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

TEST(RigidStops, JointDrivenPastItsRangeStopsAtItsLimit) {
    const SimulationResult r = test::pendulum_shoved_into_its_stop(test::StopModel::rigid);
    ASSERT_NE(r.status, TrialStatus::unstable) << r.status_reason;
    EXPECT_EQ(r.settings.at("rigid_stops"), 1.0);
    EXPECT_GT(r.settings.at("solver.stop_rows_solved"), 0.0);
    const double worst = test::largest_pendulum_angle(r), upper = test::kShovedStopUpperDeg * kDeg;
    std::printf("MEASURED overshoot with rigid stops: %.4f deg, largest penetration at a step's start %.4f deg\n",
                (worst - upper) / kDeg, r.settings.at("engine.stop_rows_largest_penetration_deg"));
    EXPECT_GT(worst, upper - 0.5 * kDeg);  // it did reach the stop
    EXPECT_LE(worst - upper, 0.1 * kDeg);
}

// The android tumbling in the air (no contacts, no joint damping) with its
// right forearm shoved at 8 m/s, so its limbs keep striking their stops:
// the energy lost by 0.5 s. A rigid stop takes the rate into it at any
// step, so the loss converges as the step shrinks. The stop law's bounce
// lasts about 1 ms, so each halving of the step resolves more of it, and
// the loss moves away again (measured from 1/240 s down: 45.3, 47.1, 47.7,
// 44.5, 38.7, 28.3 J; rigid: 44.8, 46.7, 47.2, 47.3, 47.2, 47.2 J).
double energy_lost_by_a_tumble(const std::string& stops, double step_s) {
    const Case c = load_case(std::string(FALLRECON_SOURCE_DIR) + "/cases/stairwell/stairwell.json",
                             {"simulation.contacts=false", "simulation.joint_damping=false", "simulation.max_time_s=0.5",
                              "initial.push.whole_body=false", "initial.push.segment=right_lower_arm",
                              "initial.push.speed=-8", "initial.angular_velocity_deg_s.0=200",
                              "initial.angular_velocity_deg_s.1=300", stops, "simulation.step_s=" + test::exact(step_s)});
    const SimulationResult r = simulate(build_case_body(c), c.scene, c.initial, c.settings);
    EXPECT_NE(r.status, TrialStatus::unstable) << r.status_reason;
    auto total = [](const TrajectorySample& t) { return t.kinetic_J + t.potential_J + t.spring_J - t.input_J; };
    return total(r.trajectory.front()) - total(r.trajectory.back());
}

TEST(RigidStops, EnergyTheStopsTakeConvergesWithTheStep) {
    const double h = 1.0 / 240.0;
    const double rigid = energy_lost_by_a_tumble("simulation.rigid_stops=true", h / 8);
    const double rigid_half = energy_lost_by_a_tumble("simulation.rigid_stops=true", h / 16);
    const double law = energy_lost_by_a_tumble("simulation.stop_rows=true", h / 8);
    const double law_half = energy_lost_by_a_tumble("simulation.stop_rows=true", h / 16);
    std::printf("MEASURED energy lost by the tumble at h/8, h/16: rigid stops %.2f, %.2f J; the stop law %.2f, %.2f J\n",
                rigid, rigid_half, law, law_half);
    ASSERT_GT(rigid_half, 10.0);  // the stops did take energy
    EXPECT_GT(std::abs(law - law_half), 0.05 * law_half);  // the case that tells the stop models apart
    EXPECT_LT(std::abs(rigid - rigid_half), 0.01 * rigid_half);
}

TEST(RigidStops, EnergyNeverIncreasesWithDampingContactsLimits) {
    const SimulationResult r = test::tumbling_chain_drop(test::StopModel::rigid);
    ASSERT_NE(r.status, TrialStatus::unstable) << r.status_reason;
    EXPECT_GT(r.settings.at("solver.stop_rows_solved"), 0.0);
    const double growth = test::largest_energy_growth(r);
    std::printf("MEASURED largest energy growth with rigid stops: %.3f J\n", growth);
    EXPECT_LT(growth, 0.5);
}

// The stairwell's 10 m/s shove from the slab's edge, heading 0: the body
// crosses the opening and the far slab, drops off its far edge and slides
// some 7 m on the lower floor. With the stop law its final pose moves by
// 0.88 m in OBJ2 between (h, r) and (h/2, r/2) (r the contact resolution),
// while a 1e-9 nudge of every unknown moves it by 4 mm and the same runs
// without stops end 1 cm apart: the step sets how much the stops absorb at
// the landing, not chaos.
SimulationResult long_shove(const std::string& stops, double step_s, double contact_resolution) {
    const Case c = load_case(std::string(FALLRECON_SOURCE_DIR) + "/cases/stairwell/stairwell.json",
                             {"initial.x=0", "initial.y=-0.05", "initial.heading_deg=0", "initial.push.speed=-10",
                              "initial.angular_velocity_deg_s.2=0", "simulation.single_point_contacts=true", stops,
                              "simulation.step_s=" + test::exact(step_s),
                              "simulation.contact_resolution=" + test::exact(contact_resolution)});
    const SimulationResult r = simulate(build_case_body(c), c.scene, c.initial, c.settings);
    EXPECT_EQ(r.status, TrialStatus::ok) << r.status_reason;
    return r;
}

Vec3 final_com(const SimulationResult& r, const std::string& segment) {
    const auto at = std::find(r.segment_names.begin(), r.segment_names.end(), segment);
    return r.final_segments.at(static_cast<std::size_t>(at - r.segment_names.begin())).com_m;
}

double obj2(const SimulationResult& a, const SimulationResult& b) {
    double sum = 0.0;
    for (const char* name : {"head", "right_upper_leg", "left_upper_leg"}) {
        const Vec3 d = final_com(a, name) - final_com(b, name);
        sum += std::hypot(d.x(), d.y());
    }
    return sum;
}

TEST(RigidStops, ViolentFallsFinalPoseConvergesWithTheStep) {
    const double h = 1.0 / 240.0, r = 0.025;
    const SimulationResult rigid = long_shove("simulation.rigid_stops=true", h, r);
    const SimulationResult rigid_half = long_shove("simulation.rigid_stops=true", h / 2, r / 2);
    const SimulationResult law = long_shove("simulation.stop_rows=true", h, r);
    const SimulationResult law_half = long_shove("simulation.stop_rows=true", h / 2, r / 2);
    std::printf("MEASURED 10 m/s shove, OBJ2 between (h, r) and (h/2, r/2): rigid stops %.3f m, the stop law %.3f m; "
                "head travel %.2f m\n",
                obj2(rigid, rigid_half), obj2(law, law_half), -final_com(rigid, "head").x());
    ASSERT_GT(-final_com(rigid, "head").x(), 10.0);  // it did slide off the far slab
    EXPECT_GT(obj2(law, law_half), 0.3);  // the case that tells the stop models apart
    EXPECT_LT(obj2(rigid, rigid_half), 0.1);
}

}  // namespace
}  // namespace fallrecon
