// simulate() on the 15-segment android of seed 003.

#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "body/android_builder.hpp"
#include "fallrecon/simulation.hpp"
#include "sim/simulate_options.hpp"
#include "test_bodies.hpp"

namespace fallrecon {
namespace {

const BodyModel& android() {
    static const BodyModel body = build_android(Subject{});
    return body;
}

double total_energy(const TrajectorySample& s) { return s.kinetic_J + s.potential_J + s.spring_J; }

TEST(AndroidSimulate, FreeFallFromFiveMetresFirstContactTime) {
    InitialConditions initial;
    initial.lift_m = 5.0;  // the lowest point (the soles) 5 m above the floor
    SimulationSettings settings;
    settings.max_time_s = 1.1;
    const SimulationResult r = simulate(android(), test::floor_scene(), initial, settings);
    ASSERT_NE(r.status, TrialStatus::unstable) << r.status_reason;
    ASSERT_FALSE(r.contacts.empty());
    const double expected = std::sqrt(2.0 * 5.0 / 9.81);
    EXPECT_NEAR(r.contacts.front().t_first_s, expected, 0.01 * expected);
    EXPECT_NE(r.contacts.front().segment.find("foot"), std::string::npos) << r.contacts.front().segment;
    // The lowest point at t = 0 is exactly 5 m up: the feet's ellipsoids.
    const TrajectorySample& first = r.trajectory.front();
    const int foot = android().segment_index("right_foot");
    const Segment& s = android().segments[foot];
    const double sole = first.segments[foot].com_m.z() + (s.ellipsoid.center_m - s.com_m).z() - s.ellipsoid.semi_axes_m.z();
    EXPECT_NEAR(sole, 5.0, 1e-9);
}

// Damping, limits and contacts off. Bullet's semi-implicit Euler drifts
// (1/2 m g^2 h per step against gravity, plus the explicit gyroscopic and
// Coriolis terms): measured -40 J of 4438 J at 1/240 s, -25 J at 1/960 s,
// -13 J at 1/1920 s; its RK4 option -6 J at 1/240 s and -2 J at 1/960 s.
TEST(AndroidSimulate, EnergyConservedTumblingInTheAir) {
    InitialConditions initial;
    initial.lift_m = 5.0;
    initial.angular_velocity_rad_s = Vec3(1.0, 2.0, 0.5);
    initial.posture_rad["right_shoulder"] = {0.6, 0.3};
    initial.posture_rad["left_knee"] = {0.8};
    SimulationSettings settings;
    settings.max_time_s = 2.0;
    settings.contacts = false;
    settings.joint_damping = false;
    settings.joint_limits = false;
    settings.rest.kinetic_energy_J = -1.0;
    for (bool rk4 : {false, true}) {
        settings.step_s = rk4 ? 1.0 / 960.0 : 1.0 / 1920.0;
        EngineOptions options;
        options.constants.use_rk4 = rk4;
        const SimulationResult r = simulate(android(), test::empty_scene(true), initial, settings, options);
        ASSERT_EQ(r.status, TrialStatus::time_limit) << r.status_reason;
        const double e0 = total_energy(r.trajectory.front());
        double worst = 0.0;
        for (const auto& s : r.trajectory) worst = std::max(worst, std::abs(total_energy(s) - e0));
        EXPECT_LT(worst, 0.005 * std::abs(e0)) << (rk4 ? "rk4" : "euler") << " E0 " << e0;
    }
}

TEST(AndroidSimulate, EnergyNeverIncreasesWithEverythingOn) {
    InitialConditions initial;
    initial.lift_m = 1.0;
    initial.angular_velocity_rad_s = Vec3(0.0, 1.5, 0.0);
    SimulationSettings settings;
    settings.max_time_s = 3.0;
    settings.sample_rate_hz = 1000.0;
    const SimulationResult r = simulate(android(), test::floor_scene(), initial, settings);
    ASSERT_NE(r.status, TrialStatus::unstable) << r.status_reason;
    EXPECT_LT(test::largest_energy_growth(r), 1.0);  // documented tolerance, docs/engine.md
}

SimulationResult stair_like_fall() {
    Scene scene = test::floor_scene();
    Surface ledge;
    ledge.name = "ledge";
    ledge.type = SurfaceType::box;
    ledge.center_m = Vec3(-1.0, 0.0, 0.9);
    ledge.size_m = Vec3(2.0, 3.0, 0.2);
    scene.surfaces.push_back(ledge);
    InitialConditions initial;
    initial.x_m = -0.3;
    initial.floor_z_m = 1.0;
    initial.push.enabled = true;
    initial.push.kind = PushKind::velocity_change;
    initial.push.speed_m_s = 1.5;
    initial.push.direction = Vec3(1, 0, 0);
    SimulationSettings settings;
    settings.max_time_s = 1.5;
    return simulate(android(), scene, initial, settings);
}

void expect_identical(const SimulationResult& a, const SimulationResult& b) {
    ASSERT_EQ(a.steps, b.steps);
    ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
    for (std::size_t i = 0; i < a.final_segments.size(); ++i) {
        EXPECT_EQ(a.final_segments[i].com_m, b.final_segments[i].com_m);
        EXPECT_EQ(a.final_segments[i].orientation.coeffs(), b.final_segments[i].orientation.coeffs());
    }
    for (std::size_t i = 0; i < a.trajectory.size(); ++i) EXPECT_EQ(a.trajectory[i].kinetic_J, b.trajectory[i].kinetic_J);
    ASSERT_EQ(a.contacts.size(), b.contacts.size());
    for (std::size_t i = 0; i < a.contacts.size(); ++i) EXPECT_EQ(a.contacts[i].peak_force_N, b.contacts[i].peak_force_N);
    EXPECT_EQ(a.hic15, b.hic15);
}

TEST(AndroidSimulate, DeterministicSequentialAndInTwoThreads) {
    const SimulationResult first = stair_like_fall();
    ASSERT_NE(first.status, TrialStatus::unstable) << first.status_reason;
    ASSERT_FALSE(first.contacts.empty());
    const SimulationResult second = stair_like_fall();
    expect_identical(first, second);
    SimulationResult in_thread_a, in_thread_b;
    std::thread a([&] { in_thread_a = stair_like_fall(); });
    std::thread b([&] { in_thread_b = stair_like_fall(); });
    a.join();
    b.join();
    expect_identical(first, in_thread_a);
    expect_identical(first, in_thread_b);
}

TEST(AndroidSimulate, JoinedSegmentsNeverCollideAndDefaultsAreRecorded) {
    const SimulationResult r = stair_like_fall();
    for (const ContactEvent& c : r.contacts) {
        for (const Joint& j : android().joints) {
            const bool joined = (c.segment == j.parent && c.other == j.child) || (c.segment == j.child && c.other == j.parent);
            EXPECT_FALSE(joined) << c.segment << " / " << c.other;
        }
    }
    EXPECT_EQ(r.settings.at("multibody.linear_damping"), 0.0);
    EXPECT_EQ(r.settings.at("multibody.angular_damping"), 0.0);
    EXPECT_GE(r.settings.at("multibody.max_coordinate_velocity_rad_s"), 1e3);
    EXPECT_EQ(r.settings.at("multibody.can_sleep"), 0.0);
    EXPECT_EQ(r.settings.at("bullet.double_precision"), 1.0);
    EXPECT_EQ(r.settings.at("bullet.solver_iterations"), 20.0);
    EXPECT_EQ(r.settings.at("bullet.version"), 324.0);
    std::size_t dofs = 0;
    for (const Joint& j : android().joints) dofs += j.dofs.size();
    EXPECT_EQ(r.settings.at("multibody.dofs"), static_cast<double>(dofs));
    EXPECT_FALSE(r.settings_text.at("collision.self_collision_excluded").empty());
}

TEST(AndroidSimulate, RestsAfterToppling) {
    InitialConditions initial;
    initial.angular_velocity_rad_s = Vec3(0.0, 2.0, 0.0);
    SimulationSettings settings;
    settings.max_time_s = 5.0;
    const SimulationResult r = simulate(android(), test::floor_scene(), initial, settings);
    EXPECT_EQ(r.status, TrialStatus::ok) << r.status_reason;
    EXPECT_EQ(r.status_reason, "at rest");
    EXPECT_LT(r.end_time_s, 4.0);
    for (std::size_t i = 1; i < r.contacts.size(); ++i) EXPECT_LE(r.contacts[i - 1].t_first_s, r.contacts[i].t_first_s);
}

}  // namespace
}  // namespace fallrecon
