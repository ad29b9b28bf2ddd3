// Every bad case input is an InputError naming the file, the JSON Pointer of
// the offending value and what was expected.
#include <gtest/gtest.h>

#include <functional>

#include "case_test_support.hpp"
#include "scene/case_json.hpp"

namespace fallrecon {
namespace {

using nlohmann::json;

// A valid case to break one field at a time.
json valid_case() {
    return {{"schema", "fallrecon.case/1"},
            {"name", "base"},
            {"body", {{"builder", "android"}, {"height_m", 1.75}, {"mass_kg", 75.0}, {"sex", "male"}}},
            {"scene",
             {{"surfaces",
               {{{"name", "floor"}, {"type", "plane"}, {"point_m", {0, 0, 0}}, {"normal", {0, 0, 1}}},
                {{"name", "slab"},
                 {"type", "box"},
                 {"center_m", {0, 0, 2.9}},
                 {"size_m", {4, 4, 0.2}},
                 {"material", {{"friction", 0.5}}}}}}}},
            {"initial", {{"floor_z_m", 3.0}, {"push", {{"segment", "central_torso"}, {"direction", {1, 0, 0}}, {"speed", 2.0}}}}},
            {"simulation", {{"step_s", 0.004}, {"solver_iterations", 20}, {"rest", {{"kinetic_energy_J", 0.5}}}}}};
}

struct BadCase {
    std::string label;
    std::function<void(json&)> damage;
    std::string json_path;
    std::string expected_part;
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.label; }

class RejectedCase : public ::testing::TestWithParam<BadCase> {};

TEST_P(RejectedCase, NamesFilePathAndExpectation) {
    json j = valid_case();
    GetParam().damage(j);
    test::expect_input_error([&] { case_from_json(j, "bad.json"); }, "bad.json", GetParam().json_path,
                             GetParam().expected_part);
}

const BadCase kBadCases[] = {
    {"no_schema", [](json& j) { j.erase("schema"); }, "", "\"schema\": \"fallrecon.case/1\""},
    {"wrong_schema", [](json& j) { j["schema"] = "fallrecon.body/1"; }, "/schema", "got 'fallrecon.body/1'"},
    {"unknown_top_level_key", [](json& j) { j["simulaton"] = json::object(); }, "/simulaton", "unknown key"},
    {"unknown_push_key", [](json& j) { j["initial"]["push"]["sped"] = 2.0; }, "/initial/push/sped", "unknown key"},
    {"unknown_material_key", [](json& j) { j["scene"]["surfaces"][1]["material"]["fricton"] = 0.5; },
     "/scene/surfaces/1/material/fricton", "expected one of: friction, restitution"},
    {"text_for_a_number", [](json& j) { j["simulation"]["step_s"] = "fast"; }, "/simulation/step_s",
     "expected a number, got 'fast'"},
    {"gravity_of_two_numbers", [](json& j) { j["scene"]["gravity_m_s2"] = {0, -9.81}; }, "/scene/gravity_m_s2",
     "an array of 3 numbers"},
    {"unknown_surface_type", [](json& j) { j["scene"]["surfaces"][1]["type"] = "cylinder"; }, "/scene/surfaces/1/type",
     "\"plane\" or \"box\", got 'cylinder'"},
    {"surface_without_type", [](json& j) { j["scene"]["surfaces"][0].erase("type"); }, "/scene/surfaces/0", "\"type\""},
    {"surface_without_name", [](json& j) { j["scene"]["surfaces"][0].erase("name"); }, "/scene/surfaces/0", "\"name\""},
    {"duplicate_surface_name", [](json& j) { j["scene"]["surfaces"][1]["name"] = "floor"; }, "/scene/surfaces/1/name",
     "not used before"},
    {"negative_box_size", [](json& j) { j["scene"]["surfaces"][1]["size_m"][1] = -4.0; }, "/scene/surfaces/1/size_m/1",
     "size > 0"},
    {"zero_box_size", [](json& j) { j["scene"]["surfaces"][1]["size_m"][2] = 0.0; }, "/scene/surfaces/1/size_m/2", "size > 0"},
    {"box_without_size", [](json& j) { j["scene"]["surfaces"][1].erase("size_m"); }, "/scene/surfaces/1", "\"size_m\""},
    {"box_with_a_normal", [](json& j) { j["scene"]["surfaces"][1]["normal"] = {0, 0, 1}; }, "/scene/surfaces/1/normal",
     "no 'normal' on a box"},
    {"plane_with_a_size", [](json& j) { j["scene"]["surfaces"][0]["size_m"] = {1, 1, 1}; }, "/scene/surfaces/0/size_m",
     "no 'size_m' on a plane"},
    {"zero_plane_normal", [](json& j) { j["scene"]["surfaces"][0]["normal"] = {0, 0, 0}; }, "/scene/surfaces/0/normal",
     "non-zero"},
    {"negative_friction", [](json& j) { j["scene"]["surfaces"][1]["material"]["friction"] = -0.1; },
     "/scene/surfaces/1/material/friction", "friction >= 0"},
    {"negative_default_friction", [](json& j) { j["scene"]["default_material"] = {{"friction", -0.1}}; },
     "/scene/default_material/friction", "friction >= 0"},
    {"restitution_above_one", [](json& j) { j["scene"]["surfaces"][1]["material"]["restitution"] = 1.2; },
     "/scene/surfaces/1/material/restitution", "[0, 1]"},
    {"negative_restitution", [](json& j) { j["scene"]["surfaces"][1]["material"]["restitution"] = -0.2; },
     "/scene/surfaces/1/material/restitution", "[0, 1]"},
    {"zero_stiffness", [](json& j) { j["scene"]["surfaces"][1]["material"]["stiffness_N_per_m"] = 0.0; },
     "/scene/surfaces/1/material/stiffness_N_per_m", "> 0"},
    {"negative_damping", [](json& j) { j["scene"]["surfaces"][1]["material"]["damping_N_s_per_m"] = -5.0; },
     "/scene/surfaces/1/material/damping_N_s_per_m", "> 0"},
    {"zero_step", [](json& j) { j["simulation"]["step_s"] = 0.0; }, "/simulation/step_s", "> 0 s"},
    {"negative_step", [](json& j) { j["simulation"]["step_s"] = -0.001; }, "/simulation/step_s", "> 0 s"},
    {"zero_iterations", [](json& j) { j["simulation"]["solver_iterations"] = 0; }, "/simulation/solver_iterations", ">= 1"},
    {"fractional_iterations", [](json& j) { j["simulation"]["solver_iterations"] = 2.5; }, "/simulation/solver_iterations",
     "an integer"},
    {"zero_max_time", [](json& j) { j["simulation"]["max_time_s"] = 0.0; }, "/simulation/max_time_s", "> 0 s"},
    {"unknown_integrator", [](json& j) { j["simulation"]["integrator"] = "rk4"; }, "/simulation/integrator",
     "\"semi_implicit_euler\" or \"midpoint\""},
    {"integrator_not_a_name", [](json& j) { j["simulation"]["integrator"] = 2; }, "/simulation/integrator", "string"},
    {"zero_rest_energy", [](json& j) { j["simulation"]["rest"]["kinetic_energy_J"] = 0.0; },
     "/simulation/rest/kinetic_energy_J", "> 0 J"},
    {"speed_and_impulse", [](json& j) { j["initial"]["push"]["impulse_Ns"] = 40.0; }, "/initial/push", "not both"},
    {"push_without_magnitude", [](json& j) { j["initial"]["push"].erase("speed"); }, "/initial/push", "\"speed\""},
    {"zero_push_direction", [](json& j) { j["initial"]["push"]["direction"] = {0, 0, 0}; }, "/initial/push/direction",
     "non-zero"},
    {"negative_push_time", [](json& j) { j["initial"]["push"]["time_s"] = -0.1; }, "/initial/push/time_s", ">= 0"},
    {"negative_push_duration", [](json& j) { j["initial"]["push"]["duration_s"] = -0.1; }, "/initial/push/duration_s", ">= 0"},
    {"posture_word", [](json& j) { j["initial"]["posture"] = "sitting"; }, "/initial/posture", "\"standing\""},
    {"posture_angle_text", [](json& j) { j["initial"]["posture"] = {{"right_knee", {"bent"}}}; }, "/initial/posture/right_knee",
     "angles in degrees"},
    {"negative_lift", [](json& j) { j["initial"]["lift_m"] = -0.01; }, "/initial/lift_m", ">= 0"},
    {"height_out_of_range", [](json& j) { j["body"]["height_m"] = 2.5; }, "/body/height_m", "1.0-2.3 m"},
    {"mass_out_of_range", [](json& j) { j["body"]["mass_kg"] = 10.0; }, "/body/mass_kg", "20-250 kg"},
    {"unknown_sex", [](json& j) { j["body"]["sex"] = "other"; }, "/body/sex", "\"male\" or \"female\""},
    {"unknown_builder", [](json& j) { j["body"]["builder"] = "robot"; }, "/body/builder", "got 'robot'"},
    {"android_with_a_file", [](json& j) { j["body"]["file"] = "me.json"; }, "/body/file", "either"},
    {"file_body_with_anthropometry", [](json& j) { j["body"] = {{"file", "me.json"}, {"mass_kg", 80.0}}; }, "/body/mass_kg",
     "the file gives the body"},
    {"unknowns_not_an_array", [](json& j) { j["unknowns"] = json::object(); }, "/unknowns", "expected an array"},
    {"evidence_not_an_object", [](json& j) { j["evidence"] = 3; }, "/evidence", "expected an object"},
    {"case_not_an_object", [](json& j) { j = json::array(); }, "", "expected an object"},
};

INSTANTIATE_TEST_SUITE_P(BadInput, RejectedCase, ::testing::ValuesIn(kBadCases),
                         [](const auto& info) { return info.param.label; });

TEST(RejectedCase, TheBaseCaseItselfIsValid) { EXPECT_NO_THROW(case_from_json(valid_case(), "base.json")); }

TEST(RejectedCaseFile, SyntaxErrorGivesLineAndColumn) {
    const std::string path = test::bad_case("syntax_error");
    // The stray second comma is on line 4, column 24 of the file.
    test::expect_input_error([&] { load_case(path); }, path, "", "line 4, column 24");
}

TEST(RejectedCaseFile, MissingFileIsAnInputError) {
    const std::string path = test::bad_case("does_not_exist");
    test::expect_input_error([&] { load_case(path); }, path, "", "readable");
}

TEST(RejectedCaseFile, ShippedMalformedCasesNameTheirPaths) {
    test::expect_input_error([&] { load_case(test::bad_case("unknown_top_level_key")); }, test::bad_case("unknown_top_level_key"),
                             "/simulaton", "unknown key");
    test::expect_input_error([&] { load_case(test::bad_case("unknown_surface_type")); }, test::bad_case("unknown_surface_type"),
                             "/scene/surfaces/1/type", "cylinder");
    test::expect_input_error([&] { load_case(test::bad_case("negative_box_size")); }, test::bad_case("negative_box_size"),
                             "/scene/surfaces/0/size_m/1", "size > 0");
}

TEST(RejectedCaseFile, MessageReadsFilePathExpectation) {
    try {
        load_case(test::bad_case("negative_box_size"));
        FAIL() << "no error";
    } catch (const InputError& e) {
        const std::string message = e.what();
        EXPECT_EQ(message.rfind(test::bad_case("negative_box_size") + ": /scene/surfaces/0/size_m/1: ", 0), 0u) << message;
    }
}

}  // namespace
}  // namespace fallrecon
