// Midpoint steps (simulation.integrator "midpoint", engine/sim/simulate.cpp
// and bullet_world.cpp): the positions drift half a step with the start
// velocity, the forces, contacts and solve are taken there, and the
// positions go the other half with the solved velocity. What must hold:
// free fall exact at any step (Euler falls half a step too far), the
// invariants of issue 3 (energy kept in flight, never gained in a fall),
// and a topple traced far closer to the fine-step motion than Euler's at
// the same step, both schemes converging to the same motion.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "fallrecon/simulation.hpp"
#include "scene/case_body.hpp"
#include "scene/case_json.hpp"
#include "test_bodies.hpp"

namespace fallrecon {
namespace {

SimulationResult ball_falling_for_half_a_second(Integrator integrator) {
    SimulationSettings settings;
    settings.integrator = integrator;
    settings.contacts = false;
    settings.max_time_s = 0.5;
    settings.rest.kinetic_energy_J = -1.0;
    InitialConditions initial;
    initial.lift_m = 5.0;
    return simulate(test::single_ellipsoid(), test::empty_scene(true), initial, settings);
}

TEST(MidpointSteps, FreeFallIsExactWhereEulerFallsHalfAStepTooFar) {
    const double g = 9.81, h = SimulationSettings().step_s;
    double drop[2];
    double t = 0.0;
    for (const Integrator integrator : {Integrator::midpoint, Integrator::semi_implicit_euler}) {
        const SimulationResult r = ball_falling_for_half_a_second(integrator);
        ASSERT_EQ(r.status, TrialStatus::time_limit) << r.status_reason;
        t = r.end_time_s;
        drop[integrator == Integrator::midpoint ? 0 : 1] =
            r.trajectory.front().segments.at(0).com_m.z() - r.final_segments.at(0).com_m.z();
    }
    const double exact = 0.5 * g * t * t;
    std::printf("MEASURED free fall for %.4f s at 1/240 s: midpoint %.3e m from 1/2 g t^2, Euler %.4f m (1/2 g h t %.4f m)\n", t,
                drop[0] - exact, drop[1] - exact, 0.5 * g * h * t);
    EXPECT_NEAR(drop[0], exact, 1e-9);
    EXPECT_NEAR(drop[1] - exact, 0.5 * g * h * t, 1e-3 * exact);
}

TEST(MidpointSteps, EnergyConservedInFlightWithoutDampingContactsLimits) {
    const SimulationResult r = test::chain_tumbling_in_the_air(true, Integrator::midpoint);
    ASSERT_EQ(r.status, TrialStatus::time_limit) << r.status_reason;
    EXPECT_EQ(r.settings_text.at("integrator"), "midpoint");
    const TrajectorySample& start = r.trajectory.front();
    const double e0 = start.kinetic_J + start.potential_J + start.spring_J;
    const double worst = test::largest_energy_change(r);
    std::printf("MEASURED chain tumbling 2 s in the air, midpoint steps of 1/960 s: largest energy change %.4f J of %.1f J\n",
                worst, e0);
    // A tenth of the Euler test's 0.5 %: with the velocity terms at the
    // start velocity (session 15) this was 2.5 J.
    EXPECT_LT(worst, 0.0005 * std::abs(e0));
    // Without gravity only the internal energy (rotation and springs, 37.7 J)
    // is left. With the velocity terms mid-step the scheme is second order
    // here: the change quarters with the step, and is far below Euler's.
    // (At the start velocity it was first order and worse than Euler:
    // 2.37 J against 0.89 J at 1/960 s.)
    double change[2];
    for (int k = 0; k < 2; ++k) {
        const SimulationResult g0 = test::chain_tumbling_in_the_air(false, Integrator::midpoint, {}, 1.0 / (960.0 * (k + 1)));
        ASSERT_EQ(g0.status, TrialStatus::time_limit) << g0.status_reason;
        change[k] = test::largest_energy_change(g0);
    }
    const double euler = test::largest_energy_change(test::chain_tumbling_in_the_air(false));
    std::printf("MEASURED the same without gravity: largest change %.4f J at 1/960 s, %.4f J at 1/1920 s (Euler %.4f J at "
                "1/960 s)\n",
                change[0], change[1], euler);
    EXPECT_LT(change[1], 0.35 * change[0]);
    EXPECT_LT(change[0], euler / 5.0);
}

TEST(MidpointSteps, EnergyNeverIncreasesWithDampingContactsLimits) {
    for (const test::StopModel stops : {test::StopModel::formula, test::StopModel::rigid}) {
        const SimulationResult r = test::tumbling_chain_drop(stops, Integrator::midpoint);
        ASSERT_NE(r.status, TrialStatus::unstable) << r.status_reason;
        const double growth = test::largest_energy_growth(r);
        std::printf("MEASURED largest energy growth of the tumbling chain drop, midpoint steps, %s: %.3f J\n",
                    stops == test::StopModel::rigid ? "rigid stops" : "the stop law", growth);
        EXPECT_LT(growth, 0.5);  // the tolerance of the Euler test (docs/engine.md)
        EXPECT_GT(r.trajectory.back().dissipated_J, 0.0);
    }
}

// The stairwell's slow topple from the slab's edge (heading 90 deg, 0.1 m/s
// shove): an inverted pendulum on its feet, which amplifies every step
// error, then a fall down the opening. Its first second at h against the
// same scheme at h/8: Euler's first-order error is the step dependence
// that the convergence design measures (docs/engine.md, "Midpoint steps").
SimulationResult slow_topple(const std::string& integrator, double step_s) {
    const Case c = load_case(std::string(FALLRECON_SOURCE_DIR) + "/cases/stairwell/stairwell.json",
                             {"initial.x=0", "initial.y=-0.05", "initial.heading_deg=90", "initial.push.speed=-0.1",
                              "initial.angular_velocity_deg_s.2=0", "simulation.single_point_contacts=true",
                              "simulation.rigid_stops=true", "simulation.max_time_s=1.0", "simulation.integrator=" + integrator,
                              "simulation.step_s=" + test::exact(step_s)});
    return simulate(build_case_body(c), c.scene, c.initial, c.settings);
}

TEST(MidpointSteps, ToppleIsTracedFarCloserThanByEulerAtTheSameStep) {
    const double h = 1.0 / 240.0;
    const SimulationResult midpoint = slow_topple("midpoint", h), midpoint_fine = slow_topple("midpoint", h / 8);
    const SimulationResult euler = slow_topple("semi_implicit_euler", h), euler_fine = slow_topple("semi_implicit_euler", h / 8);
    const double midpoint_error = test::largest_final_com_distance(midpoint, midpoint_fine);
    const double euler_error = test::largest_final_com_distance(euler, euler_fine);
    const double schemes_apart = test::largest_final_com_distance(midpoint_fine, euler_fine);
    std::printf("MEASURED slow topple at 1 s, largest segment COM distance from the same scheme at h/8: midpoint %.1f mm, "
                "Euler %.1f mm; the two at h/8 %.1f mm apart\n",
                midpoint_error * 1e3, euler_error * 1e3, schemes_apart * 1e3);
    EXPECT_LT(schemes_apart, 0.03);  // the same motion
    EXPECT_GT(euler_error, 0.1);     // the case that tells the schemes apart
    EXPECT_LT(midpoint_error, euler_error / 3.0);
}

// The android shoved (3 m/s at the torso) and spinning (200 and 150 deg/s)
// for 2 s in the air, contacts off, damping and the laws on: the Coriolis,
// centrifugal and gyroscopic terms decide this motion. Taken at the start
// velocity they left the midpoint first order with half Euler's error;
// taken mid-step they cut it some twentyfold (docs/engine.md §11).
SimulationResult tumble_in_the_air(const std::string& integrator, double step_s) {
    const Case c = load_case(std::string(FALLRECON_SOURCE_DIR) + "/cases/stairwell/stairwell.json",
                             {"simulation.contacts=false", "simulation.max_time_s=2.0", "simulation.rest.min_time_s=100",
                              "initial.angular_velocity_deg_s.0=200", "initial.angular_velocity_deg_s.2=150",
                              "initial.push.speed=-3", "simulation.integrator=" + integrator,
                              "simulation.step_s=" + test::exact(step_s)});
    return simulate(build_case_body(c), c.scene, c.initial, c.settings);
}

TEST(MidpointSteps, TumbleInTheAirIsTracedWithTheVelocityTermsMidStep) {
    const double h = 1.0 / 240.0;
    double error[2];
    for (const std::string integrator : {"midpoint", "semi_implicit_euler"}) {
        const SimulationResult coarse = tumble_in_the_air(integrator, h), fine = tumble_in_the_air(integrator, h / 8);
        ASSERT_EQ(coarse.status, TrialStatus::time_limit) << coarse.status_reason;
        ASSERT_EQ(fine.status, TrialStatus::time_limit) << fine.status_reason;
        error[integrator == "midpoint" ? 0 : 1] = test::largest_final_com_distance(coarse, fine);
    }
    std::printf("MEASURED android tumbling 2 s in the air at 1/240 s, largest segment COM distance from the same scheme at "
                "h/8: midpoint %.2f mm, Euler %.2f mm\n",
                error[0] * 1e3, error[1] * 1e3);
    EXPECT_LT(error[0], 0.005);
    EXPECT_LT(error[0], error[1] / 8.0);
}

}  // namespace
}  // namespace fallrecon
