// Physical checks of simulate() on small bodies built in code.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fallrecon/error.hpp"
#include "fallrecon/simulation.hpp"
#include "sim/simulate_options.hpp"
#include "test_bodies.hpp"

namespace fallrecon {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double total_energy(const TrajectorySample& s) { return s.kinetic_J + s.potential_J + s.spring_J; }

TEST(Simulate, SingleEllipsoidFreeFallFirstContactTime) {
    const BodyModel body = test::single_ellipsoid();
    const Scene scene = test::floor_scene();
    InitialConditions initial;
    initial.lift_m = 5.0;  // lowest point 5 m above the floor
    SimulationSettings settings;
    settings.max_time_s = 1.2;
    const SimulationResult r = simulate(body, scene, initial, settings);
    ASSERT_FALSE(r.contacts.empty());
    const double expected = std::sqrt(2.0 * 5.0 / 9.81);
    EXPECT_NEAR(r.contacts.front().t_first_s, expected, 0.01 * expected);
    EXPECT_EQ(r.contacts.front().segment, "ball");
    EXPECT_EQ(r.contacts.front().other, "floor");
}

TEST(Simulate, PushImpulseChangesComVelocityByJOverM) {
    const BodyModel body = test::chain();
    const Scene scene = test::empty_scene(false);
    SimulationSettings settings;
    settings.max_time_s = 0.3;
    settings.contacts = false;
    settings.sample_rate_hz = 1e4;  // every step
    // A finite difference of COM positions is off by h/2 * (COM acceleration
    // from joint rates), about 2 % at 1/240 s after a 20 N s head push:
    // 1/960 s keeps the measurement inside the 1 %.
    settings.step_s = 1.0 / 960.0;
    const double mass = 38.5 + 4 * 1e-3;  // segments + the neck's and shoulder's dummy links
    for (const char* segment : {"head", "torso"}) {
        for (double duration : {0.0, 0.05}) {
            InitialConditions initial;
            initial.push.enabled = true;
            initial.push.kind = PushKind::impulse;
            initial.push.segment = segment;
            initial.push.impulse_N_s = 20.0;
            initial.push.direction = Vec3(1, 0, -1);
            initial.push.time_s = 0.1;
            initial.push.duration_s = duration;
            const SimulationResult r = simulate(body, scene, initial, settings);
            ASSERT_NE(r.status, TrialStatus::unstable) << r.status_reason;
            const auto com = [&](const TrajectorySample& s) {
                Vec3 c = Vec3::Zero();
                for (std::size_t i = 0; i < s.segments.size(); ++i) c += body.segments[i].mass_kg * s.segments[i].com_m;
                return Vec3(c / 38.5);
            };
            // The COM velocity over the first step that ends after the push
            // (positions advance with the end-of-step velocity). Later, the
            // integrator's momentum drift at the high joint rates a head push
            // causes adds up to about 1 % per 0.1 s at 1/240 s (measured).
            std::size_t k = 1;
            while (r.trajectory[k].t_s < 0.1 + duration + 1e-9) ++k;
            const Vec3 v = (com(r.trajectory[k]) - com(r.trajectory[k - 1])) /
                           (r.trajectory[k].t_s - r.trajectory[k - 1].t_s);
            const Vec3 expected = 20.0 / mass * Vec3(1, 0, -1).normalized();
            EXPECT_LT((v - expected).norm(), 0.01 * expected.norm())
                << segment << " duration " << duration << " v " << v.transpose();
        }
    }
}

// Free tumbling (no floor) with damping, limits and contacts off: the step
// is 1/960 s, since Bullet's semi-implicit Euler loses 1/2 m g^2 h per step
// against gravity and drifts with the gyroscopic terms (docs/engine.md).
TEST(Simulate, EnergyConservedInFlightWithoutDampingContactsLimits) {
    const SimulationResult r = test::chain_tumbling_in_the_air(true);
    ASSERT_EQ(r.status, TrialStatus::time_limit) << r.status_reason;
    EXPECT_LT(test::largest_energy_change(r), 0.005 * std::abs(total_energy(r.trajectory.front())));

    // Without gravity only the internal energy (rotation + springs) is
    // left: Bullet's Euler integrator keeps it within a few per cent at
    // this step (measured 2 %), its RK4 option within 0.5 %.
    for (bool rk4 : {false, true}) {
        EngineOptions options;
        options.constants.use_rk4 = rk4;
        const SimulationResult g0 = test::chain_tumbling_in_the_air(false, Integrator::semi_implicit_euler, options);
        ASSERT_EQ(g0.status, TrialStatus::time_limit) << g0.status_reason;
        EXPECT_LT(test::largest_energy_change(g0), (rk4 ? 0.005 : 0.03) * total_energy(g0.trajectory.front()))
            << (rk4 ? "rk4" : "euler");
    }
}

TEST(Simulate, EnergyNeverIncreasesWithDampingContactsLimits) {
    const SimulationResult r = test::tumbling_chain_drop(test::StopModel::formula);
    ASSERT_NE(r.status, TrialStatus::unstable) << r.status_reason;
    // Documented tolerance (docs/engine.md): 0.5 J.
    EXPECT_LT(test::largest_energy_growth(r), 0.5);
    EXPECT_GT(r.trajectory.back().dissipated_J, 0.0);
}

TEST(Simulate, JointDrivenPastItsRangeOvershootsAtMostThreeDegrees) {
    const SimulationResult r = test::pendulum_shoved_into_its_stop(test::StopModel::formula);
    ASSERT_NE(r.status, TrialStatus::unstable) << r.status_reason;
    const double worst = test::largest_pendulum_angle(r), upper = test::kShovedStopUpperDeg * kDeg;
    EXPECT_GT(worst, upper);  // it did reach the stop
    EXPECT_LE(worst - upper, 3.0 * kDeg) << "overshoot " << (worst - upper) / kDeg << " deg";
}

TEST(Simulate, RestDetectionStopsABodyLyingOnTheFloor) {
    const BodyModel body = test::single_ellipsoid();
    const Scene scene = test::floor_scene();
    InitialConditions initial;
    initial.lift_m = 0.0;
    SimulationSettings settings;
    settings.max_time_s = 4.0;
    settings.rest.min_time_s = 0.0;
    const SimulationResult r = simulate(body, scene, initial, settings);
    EXPECT_EQ(r.status, TrialStatus::ok);
    EXPECT_EQ(r.status_reason, "at rest");
    EXPECT_LT(r.end_time_s, 1.0);
    // ... and never before rest.min_time_s.
    settings.rest.min_time_s = 1.5;
    const SimulationResult later = simulate(body, scene, initial, settings);
    EXPECT_EQ(later.status, TrialStatus::ok);
    EXPECT_GE(later.end_time_s, 1.5 - 1e-9);
    EXPECT_LT(later.end_time_s, 1.6);
}

TEST(Simulate, ContactEventsAreOrderedByFirstContact) {
    const BodyModel body = test::chain();
    const Scene scene = test::floor_scene();
    InitialConditions initial;
    initial.lift_m = 0.5;
    initial.angular_velocity_rad_s = Vec3(-4.0, 0.0, 0.0);  // rolls onto the arm side
    SimulationSettings settings;
    settings.max_time_s = 2.0;
    const SimulationResult r = simulate(body, scene, initial, settings);
    ASSERT_GE(r.contacts.size(), 2u);
    for (std::size_t i = 1; i < r.contacts.size(); ++i)
        EXPECT_LE(r.contacts[i - 1].t_first_s, r.contacts[i].t_first_s);
    for (const auto& c : r.contacts) {
        EXPECT_NE(body.find_segment(c.segment), nullptr);
        EXPECT_GT(c.peak_force_N, 0.0);
        EXPECT_GT(c.impulse_N_s, 0.0);
        EXPECT_GE(c.t_peak_s, c.t_first_s);
    }
}

TEST(Simulate, UnstableTrialIsFlaggedNotThrown) {
    // Explicit springs (theta 0, no implicit stop) of absurd stiffness at a
    // coarse step: the integration diverges.
    const BodyModel body = test::pendulum(1e6, 0.0, -170, 170);
    const Scene scene = test::empty_scene(false);
    SimulationSettings settings;
    settings.contacts = false;
    settings.step_s = 1.0 / 60.0;
    settings.max_time_s = 2.0;
    InitialConditions initial;
    initial.posture_rad["knee"] = {0.3};
    EngineOptions options;
    options.spring_theta = 0.0;
    SimulationResult r;
    EXPECT_NO_THROW(r = simulate(body, scene, initial, settings, options));
    EXPECT_EQ(r.status, TrialStatus::unstable);
    EXPECT_FALSE(r.status_reason.empty());
}

TEST(Simulate, HalvingTheStepChangesHeadFirstPeakForceByLessThanFivePercent) {
    const BodyModel body = test::inverted_head_body();
    InitialConditions initial;
    initial.lift_m = 1.0;
    double peak[2];
    for (int i = 0; i < 2; ++i) {
        SimulationSettings settings;
        settings.step_s = i == 0 ? 1.0 / 240.0 : 1.0 / 480.0;
        settings.max_time_s = 1.5;
        const SimulationResult r = simulate(body, test::floor_scene(), initial, settings);
        ASSERT_NE(r.status, TrialStatus::unstable) << r.status_reason;
        ASSERT_FALSE(r.contacts.empty());
        EXPECT_EQ(r.contacts.front().segment, "head");
        peak[i] = r.head_peak_force_N;
    }
    EXPECT_GT(peak[0], 1000.0);
    EXPECT_LT(std::abs(peak[0] - peak[1]), 0.05 * peak[1]) << peak[0] << " vs " << peak[1];
}

TEST(Simulate, BadStepIsAnInputError) {
    SimulationSettings settings;
    settings.step_s = 0.0;
    EXPECT_THROW(simulate(test::single_ellipsoid(), test::floor_scene(), InitialConditions{}, settings), InputError);
    InitialConditions unknown_segment;
    unknown_segment.push.enabled = true;
    unknown_segment.push.segment = "tail";
    EXPECT_THROW(simulate(test::single_ellipsoid(), test::floor_scene(), unknown_segment, SimulationSettings{}),
                 InputError);
    InitialConditions unknown_joint;
    unknown_joint.posture_rad["hip"] = {0.1};
    EXPECT_THROW(simulate(test::single_ellipsoid(), test::floor_scene(), unknown_joint, SimulationSettings{}),
                 InputError);
}

}  // namespace
}  // namespace fallrecon
