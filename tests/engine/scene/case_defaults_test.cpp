// A case that gives only its schema gets every default of case.hpp; units
// convert at the interface; reserved sections are kept as raw JSON.
#include <gtest/gtest.h>

#include <cmath>

#include "case_test_support.hpp"
#include "scene/case_json.hpp"

namespace fallrecon {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(CaseDefaults, MinimalCaseGetsTheDocumentedDefaults) {
    const Case c = case_from_json({{"schema", "fallrecon.case/1"}}, "dir/minimal.json");
    EXPECT_EQ(c.name, "minimal");  // the file's stem when the case has no name
    EXPECT_EQ(c.file, "dir/minimal.json");

    const BodySpec body;
    EXPECT_EQ(c.body_spec.builder, body.builder);
    EXPECT_EQ(c.body_spec.height_m, body.height_m);
    EXPECT_EQ(c.body_spec.mass_kg, body.mass_kg);
    EXPECT_EQ(c.body_spec.sex, body.sex);

    EXPECT_TRUE(c.scene.gravity_m_s2.isApprox(Vec3(0, 0, -9.81)));
    EXPECT_TRUE(c.scene.surfaces.empty());

    const InitialConditions initial;
    EXPECT_EQ(c.initial.x_m, initial.x_m);
    EXPECT_EQ(c.initial.floor_z_m, initial.floor_z_m);
    EXPECT_TRUE(c.initial.posture_rad.empty());
    EXPECT_FALSE(c.initial.push.enabled);

    const SimulationSettings settings;
    EXPECT_EQ(c.settings.step_s, settings.step_s);
    EXPECT_EQ(c.settings.solver_iterations, settings.solver_iterations);
    EXPECT_EQ(c.settings.max_time_s, settings.max_time_s);
    EXPECT_EQ(c.settings.sample_rate_hz, settings.sample_rate_hz);
    EXPECT_EQ(c.settings.self_collision, settings.self_collision);
    EXPECT_FALSE(c.settings.single_point_contacts);  // every figure so far is of the manifold's points
    EXPECT_FALSE(c.settings.stop_rows);  // ... and of the stops' per-DOF formula
    EXPECT_FALSE(c.settings.rigid_stops);  // ... of the stop law
    EXPECT_EQ(c.settings.rest.kinetic_energy_J, settings.rest.kinetic_energy_J);
    EXPECT_EQ(c.settings.rest.hold_s, settings.rest.hold_s);
    EXPECT_EQ(c.settings.energy_growth_tolerance_J, settings.energy_growth_tolerance_J);
    EXPECT_TRUE(c.extra.is_object());
    EXPECT_TRUE(c.extra.empty());
}

TEST(CaseDefaults, PushDefaultsAndDirectionIsNormalised) {
    const nlohmann::json j = {{"schema", "fallrecon.case/1"},
                              {"initial", {{"push", {{"impulse_Ns", 30.0}, {"direction", {0.0, 3.0, 4.0}}}}}}};
    const Push push = case_from_json(j).initial.push;
    EXPECT_TRUE(push.enabled);
    EXPECT_EQ(push.segment, "central_torso");
    EXPECT_EQ(push.kind, PushKind::impulse);
    EXPECT_DOUBLE_EQ(push.impulse_N_s, 30.0);
    EXPECT_NEAR(push.direction.y(), 0.6, 1e-15);
    EXPECT_NEAR(push.direction.z(), 0.8, 1e-15);
    EXPECT_EQ(push.time_s, 0.0);
    EXPECT_EQ(push.duration_s, 0.0);
}

TEST(CaseDefaults, DegreesInTheFileAreRadiansInTheCase) {
    const nlohmann::json j = {{"schema", "fallrecon.case/1"},
                              {"initial",
                               {{"heading_deg", 90.0},
                                {"angular_velocity_deg_s", {0.0, 0.0, -10.0}},
                                {"posture", {{"right_knee", {-30.0}}, {"lumbar_spine", {5.0, 0.0, -2.0}}}}}},
                              {"scene",
                               {{"surfaces",
                                 {{{"name", "step"}, {"type", "box"}, {"center_m", {1, 0, 0.1}},
                                   {"size_m", {0.3, 1, 0.2}}, {"rotation_deg", {0, 0, 45}}}}}}}};
    const Case c = case_from_json(j);
    EXPECT_NEAR(c.initial.heading_rad, kPi / 2, 1e-15);
    EXPECT_NEAR(c.initial.angular_velocity_rad_s.z(), -10.0 * kPi / 180, 1e-15);
    ASSERT_EQ(c.initial.posture_rad.at("right_knee").size(), 1u);
    EXPECT_NEAR(c.initial.posture_rad.at("right_knee")[0], -kPi / 6, 1e-15);
    EXPECT_EQ(c.initial.posture_rad.at("lumbar_spine").size(), 3u);
    EXPECT_NEAR(c.scene.surfaces[0].rotation_rad.z(), kPi / 4, 1e-15);
}

TEST(CaseDefaults, SurfaceWithoutMaterialTakesTheDefaultMaterial) {
    const nlohmann::json j = {
        {"schema", "fallrecon.case/1"},
        {"scene",
         {{"default_material", {{"friction", 0.9}}},
          {"surfaces",
           {{{"name", "a"}, {"type", "plane"}},
            {{"name", "b"}, {"type", "plane"}, {"material", {{"restitution", 0.3}}}}}}}}};
    const Case c = case_from_json(j);
    const SurfaceMaterial builtin;
    EXPECT_EQ(c.scene.surfaces[0].material.friction, 0.9);
    EXPECT_EQ(c.scene.surfaces[0].material.restitution, builtin.restitution);
    EXPECT_EQ(c.scene.surfaces[1].material.friction, 0.9);
    EXPECT_EQ(c.scene.surfaces[1].material.restitution, 0.3);
    EXPECT_EQ(c.scene.surfaces[1].material.stiffness_N_per_m, builtin.stiffness_N_per_m);
    EXPECT_TRUE(c.scene.surfaces[0].normal.isApprox(Vec3::UnitZ()));
}

TEST(CaseDefaults, BodyFromAFileIsResolvedAgainstTheCaseFolder) {
    const Case c = case_from_json({{"schema", "fallrecon.case/1"}, {"body", {{"file", "../bodies/me.json"}}}},
                                  "/data/cases/fall.json");
    EXPECT_EQ(c.body_spec.builder, "file");
    EXPECT_EQ(c.body_spec.file, "../bodies/me.json");
    EXPECT_EQ(body_file_path(c), "/data/bodies/me.json");
}

TEST(CaseDefaults, ReservedSectionsAreKeptAsRawJson) {
    const nlohmann::json unknowns = {{{"name", "v"}, {"path", "initial.push.speed"}, {"range", {-10, -0.1}}, {"levels", 5}}};
    const nlohmann::json evidence = {{"found_posture", {{"head", {{"x", 1.5}}}}}};
    const Case c = case_from_json({{"schema", "fallrecon.case/1"},
                                   {"unknowns", unknowns},
                                   {"evidence", evidence},
                                   {"effects", nlohmann::json::array()}});
    EXPECT_EQ(c.extra.at("unknowns"), unknowns);
    EXPECT_EQ(c.extra.at("evidence"), evidence);
    EXPECT_TRUE(c.extra.at("effects").is_array());
    EXPECT_FALSE(c.extra.contains("search"));
}

}  // namespace
}  // namespace fallrecon
