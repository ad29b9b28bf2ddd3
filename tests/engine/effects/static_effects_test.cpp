// Static effects edit copies of the immutable descriptions: each changes
// exactly what it names, and the time-dependent ones land in the drives.

#include <gtest/gtest.h>

#include <numbers>
#include <span>

#include "body/passive_law_eval.hpp"
#include "effects_test_support.hpp"

namespace fallrecon {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
using nlohmann::json;

using test::android;

const Dof& dof_of(const BodyModel& body, const std::string& joint, int k) { return body.find_joint(joint)->dofs[k]; }

// The DOF's law at `q` (own angle; coupled inputs at standing).
double torque(const Dof& dof, double q) {
    const double inputs[3] = {q, 0.0, 0.0};
    return evaluate_law(dof.law, dof.range, q, std::span<const double>(inputs, 3)).torque_Nm;
}

TEST(StaticEffects, SegmentInertiaScalesMassAndInertiaAndMovesTheCom) {
    const CaseTrial t = test::with_effects(
        json::parse(R"([{"type": "segment_inertia", "segment": "left_lower_arm", "mass_scale": 1.3, "com_offset_m": [0.01, 0, -0.02]}])"),
        android(), test::floor_scene());
    const Segment& before = *android().find_segment("left_lower_arm");
    const Segment& after = *t.body.find_segment("left_lower_arm");
    EXPECT_NEAR(after.mass_kg, 1.3 * before.mass_kg, 1e-12);
    EXPECT_NEAR((after.inertia_kg_m2 - 1.3 * before.inertia_kg_m2).norm(), 0.0, 1e-12);
    EXPECT_NEAR((after.com_m - before.com_m - Vec3(0.01, 0, -0.02)).norm(), 0.0, 1e-12);
    EXPECT_NEAR(t.body.total_mass_kg(), android().total_mass_kg() + 0.3 * before.mass_kg, 1e-9);
    EXPECT_EQ(t.body.find_segment("right_lower_arm")->mass_kg, android().find_segment("right_lower_arm")->mass_kg);
}

TEST(StaticEffects, JointLawScaleScalesTheCurveOfEveryLawTypeAndKeepsTheStops) {
    const CaseTrial t = test::with_effects(json::parse(R"([
        {"type": "joint_law_scale", "joint": "right_knee", "scale": 0.5},
        {"type": "joint_law_scale", "joint": "left_shoulder", "scale": 0},
        {"type": "joint_law_scale", "joint": "lumbar_spine", "dof": "lateral_bending", "scale": 3}])"),
                                           android(), test::floor_scene());
    // Exponential (knee), inside the range.
    for (double q : {10.0, 60.0, 120.0})
        EXPECT_NEAR(torque(dof_of(t.body, "right_knee", 0), q * kDeg), 0.5 * torque(dof_of(android(), "right_knee", 0), q * kDeg), 1e-9);
    // Exponential and spline (shoulder), scale 0: no torque inside the range,
    // the hard stop still restoring beyond it.
    for (int k : {0, 1}) {
        const Dof& d = dof_of(t.body, "left_shoulder", k);
        EXPECT_NEAR(torque(d, 20 * kDeg), 0.0, 1e-12);
        EXPECT_GT(torque(d, d.range.lower_rad - 1 * kDeg), 0.5);
        EXPECT_LT(torque(d, d.range.upper_rad + 1 * kDeg), -0.5);
        EXPECT_NE(torque(dof_of(android(), "left_shoulder", k), 20 * kDeg), 0.0);
    }
    // Linear, one DOF only.
    EXPECT_NEAR(torque(dof_of(t.body, "lumbar_spine", 1), 10 * kDeg), 3.0 * torque(dof_of(android(), "lumbar_spine", 1), 10 * kDeg), 1e-9);
    EXPECT_EQ(torque(dof_of(t.body, "lumbar_spine", 0), 10 * kDeg), torque(dof_of(android(), "lumbar_spine", 0), 10 * kDeg));
}

TEST(StaticEffects, RangeTissueSurfaceFrictionContactOffAndAngularVelocity) {
    Scene scene = test::floor_scene();
    InitialConditions initial;
    initial.angular_velocity_rad_s = Vec3(0, 0, 0.1);
    const CaseTrial t = test::with_effects(json::parse(R"([
        {"type": "joint_range", "joint": "left_hip", "dof": 0, "lower_deg": -30, "upper_deg": 50},
        {"type": "contact_compliance", "segment": "head", "stiffness_N_per_m": 4e6, "damping_N_s_per_m": 800},
        {"type": "contact_compliance", "segment": "head", "damping_N_s_per_m": 900},
        {"type": "contact_compliance", "surface": "floor", "stiffness_N_per_m": 1e9},
        {"type": "surface_friction", "surface": "floor", "friction": 0.25},
        {"type": "segment_contact_off", "segments": ["left_upper_arm", "left_lower_arm"]},
        {"type": "initial_angular_velocity", "angular_velocity_deg_s": [0, -30, 0]}])"),
                                           android(), scene, initial);
    EXPECT_NEAR(dof_of(t.body, "left_hip", 0).range.upper_rad, 50 * kDeg, 1e-12);
    EXPECT_NEAR(dof_of(t.body, "left_hip", 0).range.lower_rad, -30 * kDeg, 1e-12);
    EXPECT_NEAR(dof_of(t.body, "right_hip", 0).range.upper_rad, dof_of(android(), "right_hip", 0).range.upper_rad, 1e-12);
    ASSERT_TRUE(t.body.find_segment("head")->contact.has_value());
    EXPECT_EQ(t.body.find_segment("head")->contact->stiffness_N_per_m, 4e6);  // kept by the second effect
    EXPECT_EQ(t.body.find_segment("head")->contact->damping_N_s_per_m, 900);
    EXPECT_EQ(t.scene.surfaces[0].material.stiffness_N_per_m, 1e9);
    EXPECT_EQ(t.scene.surfaces[0].material.damping_N_s_per_m, SurfaceMaterial{}.damping_N_s_per_m);
    EXPECT_EQ(t.scene.surfaces[0].material.friction, 0.25);
    EXPECT_FALSE(t.body.find_segment("left_upper_arm")->collides);
    EXPECT_FALSE(t.body.find_segment("left_lower_arm")->collides);
    EXPECT_TRUE(t.body.find_segment("right_lower_arm")->collides);
    EXPECT_NEAR((t.initial.angular_velocity_rad_s - Vec3(0, -30 * kDeg, 0.1)).norm(), 0.0, 1e-12);
}

// On a surface with the cubic law the compliance effect sets the cubic
// law's values; the linear pair, which that law does not use, is refused
// (it would change nothing), and so are cubic values on a linear surface.
TEST(StaticEffects, ContactComplianceOfACubicLawSurface) {
    Scene scene = test::floor_scene();
    scene.surfaces[0].material.law = ContactLawType::cubic;
    scene.surfaces[0].material.cubic_stiffness_N_per_m3 = 3.5e9;
    scene.surfaces[0].material.cubic_damping_s_per_m = 6.0;
    const CaseTrial t = test::with_effects(
        json::parse(R"([{"type": "contact_compliance", "surface": "floor", "cubic_stiffness_N_per_m3": 1.2e9}])"), android(), scene);
    EXPECT_EQ(t.scene.surfaces[0].material.cubic_stiffness_N_per_m3, 1.2e9);
    EXPECT_EQ(t.scene.surfaces[0].material.cubic_damping_s_per_m, 6.0);
    test::expect_input_error(
        [&] {
            test::with_effects(json::parse(R"([{"type": "contact_compliance", "surface": "floor", "stiffness_N_per_m": 1e5}])"),
                               android(), scene);
        },
        "/effects/0/stiffness_N_per_m", "has the cubic contact law");
    test::expect_input_error(
        [&] {
            test::with_effects(json::parse(R"([{"type": "contact_compliance", "surface": "floor", "cubic_damping_s_per_m": 2}])"),
                               android(), test::floor_scene());
        },
        "/effects/0/cubic_damping_s_per_m", "linear spring-damper law");
}

TEST(StaticEffects, TimeDependentEffectsBecomeDrivesWithResolvedDofs) {
    const CaseTrial t = test::with_effects(json::parse(R"([
        {"type": "push", "segment": "central_torso", "impulse_Ns": 30, "time_s": 0.4},
        {"type": "joint_kelvin_voigt", "joint": "lumbar_spine", "dof": "twist", "stiffness_Nm_per_deg": 5, "reference_deg": 2},
        {"type": "prescribed_joint_motion", "joint": "right_hip", "to_deg": [30, 5], "end_s": 0.3},
        {"type": "prescribed_joint_motion", "joint": "left_hip", "dofs": ["abduction_adduction"], "to_deg": [10], "from_deg": [0], "end_s": 0.3},
        {"type": "joint_torque_pulse", "joint": "left_elbow", "torque_Nm": 4, "start_s": 0.1, "duration_s": 0.05}])"),
                                           android(), test::floor_scene());
    const Drives& d = t.initial.drives;
    ASSERT_EQ(d.pushes.size(), 1u);
    EXPECT_EQ(d.pushes[0].impulse_N_s, 30.0);
    EXPECT_EQ(d.pushes[0].time_s, 0.4);
    ASSERT_EQ(d.springs.size(), 1u);
    EXPECT_EQ(d.springs[0].dof, 2);
    EXPECT_NEAR(d.springs[0].stiffness_Nm_per_rad, 5.0 / kDeg, 1e-9);
    ASSERT_EQ(d.motions.size(), 3u);
    EXPECT_EQ(d.motions[0].joint, "right_hip");
    EXPECT_EQ(d.motions[1].dof, 1);
    EXPECT_NEAR(d.motions[1].to_rad, 5 * kDeg, 1e-12);
    EXPECT_FALSE(d.motions[0].from_rad.has_value());
    EXPECT_EQ(d.motions[2].joint, "left_hip");
    EXPECT_EQ(d.motions[2].dof, 1);
    ASSERT_TRUE(d.motions[2].from_rad.has_value());
    ASSERT_EQ(d.torques.size(), 1u);
    EXPECT_EQ(d.torques[0].joint, "left_elbow");
    EXPECT_FALSE(d.empty());
}

}  // namespace
}  // namespace fallrecon
