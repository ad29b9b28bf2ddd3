#include "test_bodies.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <Eigen/Geometry>

#include "scene/case_body.hpp"
#include "scene/case_json.hpp"

namespace fallrecon::test {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

Segment ellipsoid_segment(const std::string& name, double mass, const Vec3& a, const Vec3& origin, const Vec3& com) {
    Segment s;
    s.name = name;
    s.mass_kg = mass;
    s.com_m = com;
    s.inertia_kg_m2 = Mat3::Zero();
    s.inertia_kg_m2(0, 0) = mass / 5.0 * (a.y() * a.y() + a.z() * a.z());
    s.inertia_kg_m2(1, 1) = mass / 5.0 * (a.x() * a.x() + a.z() * a.z());
    s.inertia_kg_m2(2, 2) = mass / 5.0 * (a.x() * a.x() + a.y() * a.y());
    s.ellipsoid.semi_axes_m = a;
    s.ellipsoid.center_m = com;
    s.origin_m = origin;
    return s;
}

Dof linear_dof(const std::string& name, const Vec3& axis, double lower_deg, double upper_deg, double k, double c) {
    Dof d;
    d.name = name;
    d.axis = axis.normalized();
    d.range = {lower_deg * kDeg, upper_deg * kDeg};
    d.law.curve = LinearLaw{k, k};
    d.damping_Nm_s_per_rad = c;
    return d;
}

BodyModel single_ellipsoid() {
    BodyModel b;
    b.name = "ball";
    b.root = "ball";
    b.segments.push_back(ellipsoid_segment("ball", 5.0, Vec3(0.12, 0.08, 0.1), Vec3(0, 0, 0.1), Vec3::Zero()));
    return b;
}

BodyModel pendulum(double k, double c, double lower_deg, double upper_deg, double upper_mass) {
    BodyModel b;
    b.name = "pendulum";
    b.root = "upper";
    b.segments.push_back(ellipsoid_segment("upper", upper_mass, Vec3(0.05, 0.05, 0.25), Vec3(0, 0, 1.0), Vec3(0, 0, -0.25)));
    b.segments.push_back(ellipsoid_segment("lower", 2.0, Vec3(0.04, 0.04, 0.2), Vec3(0, 0, 0.5), Vec3(0, 0, -0.2)));
    Joint j;
    j.name = "knee";
    j.parent = "upper";
    j.child = "lower";
    j.type = JointType::revolute;
    j.dofs = {linear_dof("flexion", Vec3::UnitY(), lower_deg, upper_deg, k, c)};
    b.joints.push_back(j);
    return b;
}

BodyModel chain() {
    BodyModel b;
    b.name = "chain";
    b.root = "torso";
    b.segments.push_back(ellipsoid_segment("torso", 30.0, Vec3(0.12, 0.18, 0.3), Vec3(0, 0, 1.0), Vec3(0, 0, 0.3)));
    b.segments.push_back(ellipsoid_segment("head", 5.0, Vec3(0.1, 0.08, 0.12), Vec3(0, 0, 1.62), Vec3(0, 0, 0.12)));
    b.segments.push_back(ellipsoid_segment("arm", 2.0, Vec3(0.05, 0.05, 0.15), Vec3(0, 0.25, 1.55), Vec3(0, 0.0, -0.15)));
    b.segments.push_back(ellipsoid_segment("forearm", 1.5, Vec3(0.04, 0.04, 0.13), Vec3(0, 0.25, 1.25), Vec3(0, 0, -0.13)));
    // Give the torso a non-diagonal inertia so the principal-axes path is exercised.
    Mat3 r = Eigen::AngleAxisd(0.3, Vec3(1, 1, 0).normalized()).toRotationMatrix();
    b.segments[0].inertia_kg_m2 = r * b.segments[0].inertia_kg_m2 * r.transpose();
    Joint neck;
    neck.name = "neck";
    neck.parent = "torso";
    neck.child = "head";
    neck.type = JointType::spherical;
    neck.dofs = {linear_dof("flexion", Vec3::UnitY(), -40, 40, 30, 0.3),
                 linear_dof("lateral", Vec3::UnitX(), -30, 30, 30, 0.3),
                 linear_dof("twist", Vec3::UnitZ(), -60, 60, 10, 0.1)};
    Joint shoulder;
    shoulder.name = "shoulder";
    shoulder.parent = "torso";
    shoulder.child = "arm";
    shoulder.type = JointType::universal;
    shoulder.dofs = {linear_dof("flexion", Vec3::UnitY(), -60, 170, 10, 0.3),
                     linear_dof("abduction", -Vec3::UnitX(), -20, 160, 10, 0.3)};
    Joint elbow;
    elbow.name = "elbow";
    elbow.parent = "arm";
    elbow.child = "forearm";
    elbow.type = JointType::revolute;
    elbow.dofs = {linear_dof("flexion", -Vec3::UnitY(), 0, 150, 5, 0.2)};
    b.joints = {neck, shoulder, elbow};
    return b;
}

BodyModel inverted_head_body() {
    BodyModel b;
    b.name = "inverted";
    b.root = "torso";
    b.segments.push_back(ellipsoid_segment("torso", 30.0, Vec3(0.12, 0.18, 0.3), Vec3(0, 0, 0.5), Vec3(0, 0, 0.3)));
    b.segments.push_back(ellipsoid_segment("head", 4.5, Vec3(0.1, 0.08, 0.12), Vec3(0, 0, 0.45), Vec3(0, 0, -0.13)));
    Joint neck;
    neck.name = "neck";
    neck.parent = "torso";
    neck.child = "head";
    neck.type = JointType::spherical;
    neck.dofs = {linear_dof("flexion", Vec3::UnitY(), -40, 40, 60, 1.0),
                 linear_dof("lateral", Vec3::UnitX(), -30, 30, 60, 1.0),
                 linear_dof("twist", Vec3::UnitZ(), -60, 60, 20, 0.3)};
    b.joints = {neck};
    return b;
}

InitialConditions crouched_shove() {
    InitialConditions initial;
    for (const char* side : {"right", "left"}) {
        initial.posture_rad[std::string(side) + "_hip"] = {30 * kDeg, 20 * kDeg};
        initial.posture_rad[std::string(side) + "_shoulder"] = {60 * kDeg, 0.0};
        initial.posture_rad[std::string(side) + "_elbow"] = {120 * kDeg};
    }
    initial.push.enabled = true;
    initial.push.segment = "central_torso";
    initial.push.direction = Vec3(1.0, 0.0, 0.0);
    initial.push.speed_m_s = 1.0;
    return initial;
}

Scene floor_scene(double stiffness, double damping) {
    Scene s;
    Surface floor;
    floor.name = "floor";
    floor.type = SurfaceType::plane;
    floor.center_m = Vec3::Zero();
    floor.normal = Vec3::UnitZ();
    floor.material.stiffness_N_per_m = stiffness;
    floor.material.damping_N_s_per_m = damping;
    s.surfaces.push_back(floor);
    return s;
}

Scene empty_scene(bool gravity) {
    Scene s;
    if (!gravity) s.gravity_m_s2 = Vec3::Zero();
    return s;
}

double largest_final_com_distance(const SimulationResult& a, const SimulationResult& b) {
    double worst = 0.0;
    for (std::size_t s = 0; s < a.final_segments.size() && s < b.final_segments.size(); ++s)
        worst = std::max(worst, (a.final_segments[s].com_m - b.final_segments[s].com_m).norm());
    return worst;
}

void expect_bit_identical(const SimulationResult& a, const SimulationResult& b, const char* name) {
    ASSERT_EQ(a.status, b.status) << name;
    EXPECT_EQ(a.end_time_s, b.end_time_s) << name;
    ASSERT_EQ(a.final_segments.size(), b.final_segments.size());
    for (std::size_t k = 0; k < a.final_segments.size(); ++k)
        for (int axis = 0; axis < 3; ++axis)
            EXPECT_EQ(a.final_segments[k].com_m[axis], b.final_segments[k].com_m[axis]) << name << " segment " << k;
    ASSERT_EQ(a.contacts.size(), b.contacts.size()) << name;
    for (std::size_t i = 0; i < a.contacts.size(); ++i) {
        EXPECT_EQ(a.contacts[i].segment, b.contacts[i].segment) << name;
        EXPECT_EQ(a.contacts[i].other, b.contacts[i].other) << name;
        EXPECT_EQ(a.contacts[i].peak_force_N, b.contacts[i].peak_force_N) << name;
        EXPECT_EQ(a.contacts[i].impulse_N_s, b.contacts[i].impulse_N_s) << name;
    }
    EXPECT_EQ(a.head_peak_force_N, b.head_peak_force_N) << name;
}

int expect_same_contacts(const SimulationResult& a, const SimulationResult& b) {
    EXPECT_EQ(a.contacts.size(), b.contacts.size());
    int between_segments = 0;
    for (std::size_t i = 0; i < a.contacts.size() && i < b.contacts.size(); ++i) {
        EXPECT_EQ(a.contacts[i].segment, b.contacts[i].segment);
        EXPECT_EQ(a.contacts[i].other, b.contacts[i].other);
        EXPECT_NEAR(a.contacts[i].peak_force_N, b.contacts[i].peak_force_N,
                    1e-6 * std::max(1.0, b.contacts[i].peak_force_N));
        const auto& names = a.segment_names;
        if (std::find(names.begin(), names.end(), a.contacts[i].other) != names.end()) ++between_segments;
    }
    return between_segments;
}

std::string exact(double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", v);
    return buffer;
}

void use_stop_model(SimulationSettings& settings, StopModel model) {
    settings.stop_rows = model == StopModel::rows;
    settings.rigid_stops = model == StopModel::rigid;
}

SimulationResult pendulum_shoved_into_its_stop(StopModel model) {
    const BodyModel body = pendulum(20.0, 0.5, -30.0, kShovedStopUpperDeg, 40.0);
    SimulationSettings settings;
    settings.contacts = false;
    settings.max_time_s = 0.6;
    settings.sample_rate_hz = 1e4;  // every step
    use_stop_model(settings, model);
    InitialConditions initial;
    initial.push.enabled = true;
    initial.push.kind = PushKind::impulse;
    initial.push.segment = "lower";
    initial.push.impulse_N_s = 20.0;
    initial.push.direction = Vec3(-1, 0, 0);
    return simulate(body, empty_scene(false), initial, settings);
}

double largest_pendulum_angle(const SimulationResult& r) {
    double worst = -1e9;
    for (const auto& s : r.trajectory) {
        Quat rel = s.segments[0].orientation.conjugate() * s.segments[1].orientation;
        if (rel.w() < 0.0) rel.coeffs() *= -1.0;
        worst = std::max(worst, 2.0 * std::atan2(rel.y(), rel.w()));
    }
    return worst;
}

SimulationResult tumbling_chain_drop(StopModel model, Integrator integrator) {
    InitialConditions initial;
    initial.lift_m = 1.0;
    initial.angular_velocity_rad_s = Vec3(2.0, 4.0, 0.0);
    SimulationSettings settings;
    settings.max_time_s = 3.0;
    settings.sample_rate_hz = 1000.0;
    settings.integrator = integrator;
    use_stop_model(settings, model);
    return simulate(chain(), floor_scene(), initial, settings);
}

SimulationResult chain_tumbling_in_the_air(bool gravity, Integrator integrator, const EngineOptions& options, double step_s) {
    InitialConditions initial;
    initial.lift_m = 5.0;
    initial.angular_velocity_rad_s = Vec3(3.0, 5.0, 1.0);
    initial.posture_rad["neck"] = {0.3, -0.2, 0.4};
    initial.posture_rad["shoulder"] = {1.0, 0.5};
    SimulationSettings settings;
    settings.integrator = integrator;
    settings.step_s = step_s;
    settings.max_time_s = 2.0;
    settings.contacts = false;
    settings.joint_damping = false;
    settings.joint_limits = false;
    settings.rest.kinetic_energy_J = -1.0;
    return simulate(chain(), empty_scene(gravity), initial, settings, options);
}

double largest_energy_change(const SimulationResult& r) {
    auto total = [](const TrajectorySample& s) { return s.kinetic_J + s.potential_J + s.spring_J; };
    const double e0 = total(r.trajectory.front());
    double worst = 0.0;
    for (const TrajectorySample& s : r.trajectory) worst = std::max(worst, std::abs(total(s) - e0));
    return worst;
}

double largest_energy_growth(const SimulationResult& r) {
    auto total = [](const TrajectorySample& s) { return s.kinetic_J + s.potential_J + s.spring_J; };
    const double e0 = total(r.trajectory.front());
    double worst = -1e9;
    for (const TrajectorySample& s : r.trajectory) worst = std::max(worst, total(s) - e0 - s.input_J);
    return worst;
}

SimulationResult stairwell_example_fall(const std::vector<std::string>& overrides, const EngineOptions& options) {
    const Case c = load_case(std::string(FALLRECON_SOURCE_DIR) + "/cases/examples/stairwell_fall.json", overrides);
    const BodyModel body = build_case_body(c);
    return simulate(body, c.scene, c.initial, c.settings, options);
}

}  // namespace fallrecon::test
