// --set overrides: applied to the case JSON before parsing, checked against
// the schema, reported against the --set key.
#include <gtest/gtest.h>

#include <cmath>

#include "case_test_support.hpp"
#include "scene/case_json.hpp"
#include "scene/overrides.hpp"

namespace fallrecon {
namespace {

std::string stairwell() { return test::example_case("stairwell_fall"); }

TEST(Overrides, NumberReplacesTheCaseValue) {
    const Case c = load_case(stairwell(), {"initial.push.speed=2.5"});
    EXPECT_DOUBLE_EQ(c.initial.push.speed_m_s, 2.5);
    EXPECT_DOUBLE_EQ(load_case(stairwell(), {"simulation.step_s=0.002"}).settings.step_s, 0.002);
}

TEST(Overrides, ValueParsingFollowsJson) {
    EXPECT_EQ(parse_override("a.b=2.5").value, nlohmann::json(2.5));
    EXPECT_EQ(parse_override("a.b=-3").value, nlohmann::json(-3));
    EXPECT_EQ(parse_override("a.b=true").value, nlohmann::json(true));
    EXPECT_EQ(parse_override("a.b=[1,0,0]").value, nlohmann::json::array({1, 0, 0}));
    EXPECT_EQ(parse_override("a.b=fast").value, nlohmann::json("fast"));
    EXPECT_EQ(parse_override("a.b=\"2.5\"").value, nlohmann::json("2.5"));
    EXPECT_EQ(parse_override("a.b=x=y").value, nlohmann::json("x=y"));  // only the first '=' splits
    EXPECT_EQ(parse_override("a.b=x=y").key, "a.b");
}

TEST(Overrides, ArrayIndexReachesANestedSurface) {
    // The stairwell's surfaces have no material of their own: the override creates it key by key.
    const Case c = load_case(stairwell(), {"scene.surfaces.1.material.friction=0.3"});
    EXPECT_DOUBLE_EQ(c.scene.surfaces[1].material.friction, 0.3);
    EXPECT_DOUBLE_EQ(c.scene.surfaces[0].material.friction, 0.6);
    EXPECT_DOUBLE_EQ(c.scene.surfaces[1].material.stiffness_N_per_m, 2.0e5);
}

TEST(Overrides, VectorComponentAndWholeVector) {
    const Case one = load_case(stairwell(), {"initial.push.direction.1=1"});
    EXPECT_NEAR(one.initial.push.direction.x(), std::sqrt(0.5), 1e-15);
    EXPECT_NEAR(one.initial.push.direction.y(), std::sqrt(0.5), 1e-15);
    const Case whole = load_case(stairwell(), {"initial.push.direction=[0,-2,0]"});
    EXPECT_TRUE(whole.initial.push.direction.isApprox(-Vec3::UnitY()));
}

TEST(Overrides, BooleanIntegerAndString) {
    const Case c = load_case(stairwell(), {"simulation.self_collision=false", "simulation.solver_iterations=50", "name=renamed",
                                           "simulation.single_point_contacts=true", "simulation.stop_rows=true",
                                           "simulation.rigid_stops=true"});
    EXPECT_FALSE(c.settings.self_collision);
    EXPECT_TRUE(c.settings.single_point_contacts);
    EXPECT_TRUE(c.settings.stop_rows);
    EXPECT_TRUE(c.settings.rigid_stops);
    EXPECT_EQ(c.settings.solver_iterations, 50);
    EXPECT_EQ(c.name, "renamed");
}

// A search's numbers at a boolean path become true/false; elsewhere they stay numbers.
TEST(Overrides, NumberForABooleanSwitchIsTrueOrFalse) {
    EXPECT_EQ(case_value_from_number("simulation.single_point_contacts", 1.0), nlohmann::json(true));
    EXPECT_EQ(case_value_from_number("simulation.self_collision", 0.0), nlohmann::json(false));
    EXPECT_EQ(case_value_from_number("simulation.stop_rows", 1.0), nlohmann::json(true));
    EXPECT_EQ(case_value_from_number("simulation.step_s", 0.5), nlohmann::json(0.5));
    EXPECT_EQ(case_value_from_number("effects.0.stiffness_Nm_per_deg", 3.0), nlohmann::json(3.0));  // raw section
    nlohmann::json c = read_case_file_json(stairwell());
    set_case_value(c, "simulation.single_point_contacts", case_value_from_number("simulation.single_point_contacts", 1.0));
    EXPECT_TRUE(case_from_json(c).settings.single_point_contacts);
}

TEST(Overrides, SchemaKnownFieldMissingFromTheCaseIsCreated) {
    const Case c = load_case(test::example_case("floor_drop"), {"simulation.sample_rate_hz=200", "initial.heading_deg=90"});
    EXPECT_DOUBLE_EQ(c.settings.sample_rate_hz, 200.0);
    EXPECT_NEAR(c.initial.heading_rad, 3.14159265358979323846 / 2, 1e-15);
}

TEST(Overrides, PushSpeedCreatesThePushOnACaseWithoutOne) {
    const std::string path = test::write_temp_case("no_push", {{"schema", "fallrecon.case/1"}});
    ASSERT_FALSE(load_case(path).initial.push.enabled);
    const Case c = load_case(path, {"initial.push.speed=2.5"});
    EXPECT_TRUE(c.initial.push.enabled);
    EXPECT_DOUBLE_EQ(c.initial.push.speed_m_s, 2.5);
    EXPECT_EQ(c.initial.push.segment, "central_torso");
}

TEST(Overrides, PostureJointOnAStandingCase) {
    const Case c = load_case(stairwell(), {"initial.posture.right_knee=[20]"});
    ASSERT_EQ(c.initial.posture_rad.count("right_knee"), 1u);
    EXPECT_NEAR(c.initial.posture_rad.at("right_knee")[0], 20.0 * 3.14159265358979323846 / 180.0, 1e-15);
    const Case back = load_case(stairwell(), {"initial.posture.right_knee=[20]", "initial.posture=standing"});
    EXPECT_TRUE(back.initial.posture_rad.empty());
}

TEST(Overrides, LaterOverrideWins) {
    EXPECT_DOUBLE_EQ(load_case(stairwell(), {"initial.push.speed=1", "initial.push.speed=3"}).initial.push.speed_m_s, 3.0);
}

TEST(Overrides, UnknownPathIsRejected) {
    test::expect_input_error([] { load_case(stairwell(), {"initial.push.sped=2"}); }, "--set", "initial.push.sped",
                             "unknown path");
    test::expect_input_error([] { load_case(stairwell(), {"simulaton.step_s=0.01"}); }, "--set", "simulaton.step_s",
                             "unknown path");
    test::expect_input_error([] { load_case(stairwell(), {"scene.surfaces.9.material.friction=0.3"}); }, "--set",
                             "scene.surfaces.9.material.friction", "has 5 entries");
    test::expect_input_error([] { load_case(stairwell(), {"scene.surfaces.first.material.friction=0.3"}); }, "--set",
                             "scene.surfaces.first.material.friction", "unknown path");
    test::expect_input_error([] { load_case(stairwell(), {"initial.push.direction.3=1"}); }, "--set",
                             "initial.push.direction.3", "unknown path");
    test::expect_input_error([] { load_case(stairwell(), {"simulation.step_s.value=1"}); }, "--set",
                             "simulation.step_s.value", "unknown path");
}

TEST(Overrides, NonNumericValueWhereANumberIsExpected) {
    test::expect_input_error([] { load_case(stairwell(), {"initial.push.speed=fast"}); }, "--set", "initial.push.speed",
                             "expected a number, got 'fast'");
    test::expect_input_error([] { load_case(stairwell(), {"simulation.self_collision=maybe"}); }, "--set",
                             "simulation.self_collision", "true or false");
    test::expect_input_error([] { load_case(stairwell(), {"simulation.single_point_contacts=1"}); }, "--set",
                             "simulation.single_point_contacts", "true or false");
    test::expect_input_error([] { load_case(stairwell(), {"simulation.stop_rows=yes"}); }, "--set",
                             "simulation.stop_rows", "true or false");
    test::expect_input_error([] { load_case(stairwell(), {"simulation.solver_iterations=2.5"}); }, "--set",
                             "simulation.solver_iterations", "an integer");
    test::expect_input_error([] { load_case(stairwell(), {"initial.push.direction=[1,0]"}); }, "--set",
                             "initial.push.direction", "an array of 3 numbers");
}

TEST(Overrides, MessageNamesTheSetKey) {
    try {
        load_case(stairwell(), {"initial.push.speed=fast"});
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_STREQ(e.what(), "--set: initial.push.speed: expected a number, got 'fast'");
    }
}

TEST(Overrides, MalformedAssignment) {
    test::expect_input_error([] { parse_override("initial.push.speed"); }, "--set", "initial.push.speed", "key=value");
    test::expect_input_error([] { parse_override("=2"); }, "--set", "=2", "dotted key");
    test::expect_input_error([] { parse_override("initial..speed=2"); }, "--set", "initial..speed=2", "dotted key");
}

TEST(Overrides, OutOfRangeValueFromSetIsReportedAgainstTheKey) {
    test::expect_input_error([] { load_case(stairwell(), {"simulation.step_s=-1"}); }, "--set", "simulation.step_s", "> 0 s");
    test::expect_input_error([] { load_case(stairwell(), {"scene.surfaces.2.size_m.0=0"}); }, "--set",
                             "scene.surfaces.2.size_m.0", "size > 0");
    // A value set as a whole object is reported with the inner path too.
    test::expect_input_error([] { load_case(stairwell(), {"initial.push={\"speed\":1,\"direction\":[0,0,0]}"}); }, "--set",
                             "initial.push", "non-zero direction");
}

TEST(Overrides, ConflictWithTheFileIsReportedAgainstTheFile) {
    // The file's push has a speed; adding an impulse makes the push (the file's object) invalid.
    test::expect_input_error([] { load_case(stairwell(), {"initial.push.impulse_Ns=30"}); }, stairwell(), "/initial/push",
                             "not both");
}

TEST(Overrides, EffectiveCaseJsonReflectsOverrides) {
    const nlohmann::json effective = effective_case_json(stairwell(), {"initial.push.speed=2.5", "scene.surfaces.0.material.friction=0.2"});
    EXPECT_EQ(effective.at("initial").at("push").at("speed"), 2.5);
    EXPECT_EQ(effective.at("scene").at("surfaces").at(0).at("material").at("friction"), 0.2);
    nlohmann::json expected = test::read_json(stairwell());
    expected["initial"]["push"]["speed"] = 2.5;
    expected["scene"]["surfaces"][0]["material"] = {{"friction", 0.2}};
    EXPECT_EQ(effective, expected);
    EXPECT_EQ(load_case(stairwell(), {"initial.push.speed=2.5", "scene.surfaces.0.material.friction=0.2"}).effective_json,
              expected);
}

TEST(Overrides, ReservedSectionsAllowReplacingExistingValuesOfTheSameType) {
    const std::string path = test::write_temp_case(
        "with_unknowns", {{"schema", "fallrecon.case/1"},
                          {"unknowns", {{{"name", "v"}, {"path", "initial.push.speed"}, {"levels", 5}}}}});
    const Case c = load_case(path, {"unknowns.0.levels=3"});
    EXPECT_EQ(c.extra.at("unknowns").at(0).at("levels"), 3);
    test::expect_input_error([&] { load_case(path, {"unknowns.0.levels=three"}); }, "--set", "unknowns.0.levels",
                             "same JSON type");
    test::expect_input_error([&] { load_case(path, {"unknowns.0.range=[0,1]"}); }, "--set", "unknowns.0.range",
                             "unknown path");
    test::expect_input_error([&] { load_case(path, {"unknowns.1.levels=3"}); }, "--set", "unknowns.1.levels", "1 entries");
}

TEST(Overrides, SetCaseValueNamesItsSourceAndReturnsThePointer) {
    nlohmann::json j = test::read_json(stairwell());
    EXPECT_EQ(set_case_value(j, "scene.surfaces.3.center_m.2", 2.8), "/scene/surfaces/3/center_m/2");
    EXPECT_EQ(j["scene"]["surfaces"][3]["center_m"][2], 2.8);
    test::expect_input_error([&] { set_case_value(j, "initial.push.speeed", 1.0, "/unknowns/0/path"); }, "/unknowns/0/path",
                             "initial.push.speeed", "unknown path");
}

}  // namespace
}  // namespace fallrecon
