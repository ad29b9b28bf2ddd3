// Reading effects: every type with its parameters and units, and bad effects
// rejected with the JSON path of the offending key (before and after the
// body is known), from a file, from --set and from the CLI.

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "effects_test_support.hpp"
#include "scene/case_json.hpp"

namespace fallrecon {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
using nlohmann::json;

template <typename T>
const T& parameters(const Effect& e) {
    return std::get<T>(e.parameters);
}

TEST(EffectsJson, ReadsEveryTypeWithItsParametersInSiAndRadians) {
    const json effects = json::parse(R"([
      {"type": "push", "name": "shove", "segment": "head", "direction": [0, 2, 0], "impulse_Ns": 12, "time_s": 0.3, "duration_s": 0.02},
      {"type": "joint_kelvin_voigt", "joint": "right_knee", "stiffness_Nm_per_deg": 2, "damping_Nm_s_per_deg": 0.1, "reference_deg": 10},
      {"type": "joint_law_scale", "joint": "left_shoulder", "scale": 0},
      {"type": "joint_range", "joint": "right_hip", "dof": "flexion_extension", "lower_deg": -30, "upper_deg": 50},
      {"type": "contact_compliance", "segments": ["head", "neck"], "stiffness_N_per_m": 1e6, "damping_N_s_per_m": 500},
      {"type": "contact_compliance", "surface": "floor", "stiffness_N_per_m": 5e4},
      {"type": "surface_friction", "surface": "floor", "friction": 0.3},
      {"type": "segment_inertia", "segment": "left_lower_arm", "mass_scale": 1.25, "com_offset_m": [0, 0, 0.01]},
      {"type": "segment_contact_off", "segment": "left_upper_arm"},
      {"type": "prescribed_joint_motion", "joint": "right_hip", "dofs": [0], "to_deg": [40], "start_s": 0.1, "end_s": 0.4,
       "hold_s": 0.05, "profile": "linear", "tracking_stiffness_Nm_per_deg": 300, "tracking_damping_Nm_s_per_deg": 3},
      {"type": "joint_torque_pulse", "joint": "lumbar_spine", "dof": "twist", "torque_Nm": -20, "start_s": 0.2, "duration_s": 0.1, "shape": "half_sine"},
      {"type": "initial_angular_velocity", "angular_velocity_deg_s": [0, 90, 0], "note": "free text is allowed"}
    ])");
    const Effects e = read_effects(effects, "case.json");
    ASSERT_EQ(e.size(), 12u);
    EXPECT_EQ(e[0].type, "push");
    EXPECT_EQ(e[0].name, "shove");
    EXPECT_EQ(e[3].pointer, "/effects/3");
    const Push& push = parameters<PushEffect>(e[0]).push;
    EXPECT_TRUE(push.enabled);
    EXPECT_FALSE(push.whole_body);
    EXPECT_EQ(push.kind, PushKind::impulse);
    EXPECT_DOUBLE_EQ(push.impulse_N_s, 12.0);
    EXPECT_NEAR((push.direction - Vec3::UnitY()).norm(), 0.0, 1e-12);
    EXPECT_DOUBLE_EQ(push.time_s, 0.3);
    EXPECT_DOUBLE_EQ(push.duration_s, 0.02);

    const auto& kv = parameters<JointKelvinVoigtEffect>(e[1]);
    EXPECT_EQ(kv.dof.joint, "right_knee");
    EXPECT_EQ(kv.dof.dof, "");
    EXPECT_NEAR(kv.stiffness_Nm_per_rad, 2.0 / kDeg, 1e-9);
    EXPECT_NEAR(kv.damping_Nm_s_per_rad, 0.1 / kDeg, 1e-9);
    EXPECT_NEAR(kv.reference_rad, 10 * kDeg, 1e-12);

    EXPECT_DOUBLE_EQ(parameters<JointLawScaleEffect>(e[2]).scale, 0.0);
    EXPECT_NEAR(parameters<JointRangeEffect>(e[3]).upper_rad, 50 * kDeg, 1e-12);
    const auto& tissue = parameters<ContactComplianceEffect>(e[4]);
    EXPECT_EQ(tissue.segments, (std::vector<std::string>{"head", "neck"}));
    EXPECT_EQ(*tissue.damping_N_s_per_m, 500.0);
    const auto& surface = parameters<ContactComplianceEffect>(e[5]);
    EXPECT_EQ(surface.surface, "floor");
    EXPECT_FALSE(surface.damping_N_s_per_m.has_value());
    EXPECT_DOUBLE_EQ(parameters<SurfaceFrictionEffect>(e[6]).friction, 0.3);
    EXPECT_DOUBLE_EQ(parameters<SegmentInertiaEffect>(e[7]).mass_scale, 1.25);
    EXPECT_EQ(parameters<SegmentContactOffEffect>(e[8]).segments.front(), "left_upper_arm");
    const auto& motion = parameters<PrescribedJointMotionEffect>(e[9]);
    EXPECT_EQ(motion.dofs, (std::vector<std::string>{"0"}));
    EXPECT_NEAR(motion.to_rad.front(), 40 * kDeg, 1e-12);
    EXPECT_TRUE(motion.from_rad.empty());
    EXPECT_EQ(motion.law.profile, MotionProfile::linear);
    EXPECT_DOUBLE_EQ(motion.law.hold_s, 0.05);
    EXPECT_NEAR(motion.law.tracking_stiffness_Nm_per_rad, 300 / kDeg, 1e-9);
    const auto& pulse = parameters<JointTorquePulseEffect>(e[10]);
    EXPECT_EQ(pulse.dof.dof, "twist");
    EXPECT_EQ(pulse.pulse.shape, PulseShape::half_sine);
    EXPECT_DOUBLE_EQ(pulse.pulse.torque_Nm, -20.0);
    EXPECT_NEAR(parameters<InitialAngularVelocityEffect>(e[11]).angular_velocity_rad_s.y(), 90 * kDeg, 1e-12);
    EXPECT_EQ(effect_types().size(), 11u);
}

TEST(EffectsJson, RejectsBadEffectsWithTheirJsonPath) {
    auto read = [](const char* text) { return [text] { read_effects(json::parse(text), "case.json"); }; };
    test::expect_input_error(read(R"({"type": "push"})"), "/effects", "an array");
    test::expect_input_error(read(R"([7])"), "/effects/0", "an effect object");
    test::expect_input_error(read(R"([{"segment": "head"}])"), "/effects/0", "joint_kelvin_voigt");
    test::expect_input_error(read(R"([{"type": "shove"}])"), "/effects/0/type", "an effect type");
    test::expect_input_error(read(R"([{"type": "push", "segment": "head", "impulse_Ns": 1, "sped": 2}])"),
                             "/effects/0/sped", "no such key");
    test::expect_input_error(read(R"([{"type": "surface_friction", "surface": "floor", "friction": "high"}])"),
                             "/effects/0/friction", "a finite number");
    test::expect_input_error(read(R"([{"type": "surface_friction", "surface": "floor", "friction": -0.1}])"),
                             "/effects/0/friction", ">= 0");
    test::expect_input_error(read(R"([{"type": "push", "segment": "head", "impulse_Ns": 1, "speed_m_s": 1}])"),
                             "/effects/0", "exactly one of");
    test::expect_input_error(read(R"([{"type": "push", "segment": "head", "impulse_Ns": 1, "direction": [0, 0, 0]}])"),
                             "/effects/0/direction", "non-zero");
    test::expect_input_error(read(R"([{"type": "segment_inertia", "segment": "head", "mass_scale": 0}])"),
                             "/effects/0/mass_scale", "> 0");
    test::expect_input_error(read(R"([{"type": "joint_range", "joint": "right_knee", "lower_deg": 10, "upper_deg": 5}])"),
                             "/effects/0/upper_deg", "above lower_deg");
    test::expect_input_error(read(R"([{"type": "prescribed_joint_motion", "joint": "right_knee", "to_deg": [10], "start_s": 0.5, "end_s": 0.2}])"),
                             "/effects/0/end_s", ">= start_s");
    test::expect_input_error(read(R"([{"type": "prescribed_joint_motion", "joint": "right_hip", "dofs": [0, 1], "to_deg": [10]}])"),
                             "/effects/0/to_deg", "one angle per DOF");
    test::expect_input_error(read(R"([{"type": "prescribed_joint_motion", "joint": "right_knee", "to_deg": [10], "end_s": 1, "profile": "cubic"}])"),
                             "/effects/0/profile", "\"smoothstep\"");
    test::expect_input_error(read(R"([{"type": "joint_torque_pulse", "joint": "right_knee", "torque_Nm": 1, "duration_s": 0}])"),
                             "/effects/0/duration_s", "> 0");
    test::expect_input_error(read(R"([{"type": "joint_kelvin_voigt", "joint": "right_knee", "dof": -1, "stiffness_Nm_per_deg": 1}])"),
                             "/effects/0/dof", "a DOF name");
    test::expect_input_error(read(R"([{"type": "contact_compliance", "segment": "head", "segments": ["neck"], "stiffness_N_per_m": 1}])"),
                             "/effects/0", "not both");
    test::expect_input_error(read(R"([{"type": "contact_compliance", "segments": ["head", 3], "stiffness_N_per_m": 1}])"),
                             "/effects/0/segments/1", "a segment name");
    test::expect_input_error(read(R"([{"type": "contact_compliance", "segment": "head", "cubic_stiffness_N_per_m3": 1e9}])"),
                             "/effects/0/cubic_stiffness_N_per_m3", "a surface for the cubic law");
    test::expect_input_error(read(R"([{"type": "contact_compliance", "surface": "floor", "cubic_stiffness_N_per_m3": 0}])"),
                             "/effects/0/cubic_stiffness_N_per_m3", "> 0 N/m^3");
    test::expect_input_error(read(R"([{"type": "initial_angular_velocity", "angular_velocity_deg_s": [0, 1]}])"),
                             "/effects/0/angular_velocity_deg_s", "3 numbers");
}

TEST(EffectsJson, ChecksAgainstTheBodyAndSceneWhenApplied) {
    auto trial = [](const char* effects) {
        return [effects] { case_trial(case_from_json(test::android_case(json::parse(effects)), "case.json")); };
    };
    test::expect_input_error(trial(R"([{"type": "surface_friction", "surface": "floor", "friction": 0.2},
                                       {"type": "surface_friction", "surface": "floor", "friction": 0.3},
                                       {"type": "push", "segment": "tail", "impulse_Ns": 1}])"),
                             "/effects/2/segment", "expected a segment of body");
    test::expect_input_error(trial(R"([{"type": "joint_law_scale", "joint": "wrist", "scale": 2}])"), "/effects/0/joint",
                             "expected a joint of body");
    test::expect_input_error(trial(R"([{"type": "joint_kelvin_voigt", "joint": "right_knee", "dof": "twist", "stiffness_Nm_per_deg": 1}])"),
                             "/effects/0/dof", "expected a DOF of joint 'right_knee'");
    test::expect_input_error(trial(R"([{"type": "joint_kelvin_voigt", "joint": "right_hip", "stiffness_Nm_per_deg": 1}])"),
                             "/effects/0", "expected a \"dof\"");
    test::expect_input_error(trial(R"([{"type": "surface_friction", "surface": "ice", "friction": 0.1}])"),
                             "/effects/0/surface", "expected a surface of the scene (floor)");
    test::expect_input_error(trial(R"([{"type": "prescribed_joint_motion", "joint": "right_knee", "to_deg": [170], "end_s": 0.2}])"),
                             "/effects/0/to_deg/0", "within the range of motion");
    test::expect_input_error(trial(R"([{"type": "contact_compliance", "segments": ["head", "neck"], "stiffness_N_per_m": 1e6}])"),
                             "/effects/0", "no soft tissue");
    test::expect_input_error(trial(R"([{"type": "contact_compliance", "segments": ["head", "nose"], "stiffness_N_per_m": 1e6, "damping_N_s_per_m": 1}])"),
                             "/effects/0/segments/1", "expected a segment of body");
    test::expect_input_error(trial(R"([{"type": "prescribed_joint_motion", "joint": "right_knee", "to_deg": [10], "end_s": 0.2},
                                       {"type": "prescribed_joint_motion", "joint": "right_knee", "to_deg": [20], "start_s": 0.1, "end_s": 0.3}])"),
                             "/effects/1/start_s", "does not overlap");
    // A narrower range must still hold the initial posture.
    const json posture = {{"initial", {{"posture", {{"right_knee", {40}}}}}}};
    test::expect_input_error(
        [&] {
            case_trial(case_from_json(
                test::android_case(json::parse(R"([{"type": "joint_range", "joint": "right_knee", "lower_deg": 0, "upper_deg": 30}])"),
                                   posture),
                "case.json"));
        },
        "/effects/0/lower_deg", "initial posture");
}

TEST(EffectsJson, TheCaseReaderChecksEffectsAndSetCanTargetTheirParameters) {
    json c = test::android_case(json::parse(R"([{"type": "surface_friction", "surface": "floor", "friction": 0.2},
                                               {"type": "segment_inertia", "segment": "head", "mass_scale": -1}])"));
    test::expect_input_error([&] { case_from_json(c, "case.json"); }, "/effects/1/mass_scale", "> 0");

    c["effects"][1]["mass_scale"] = 1.1;
    const std::filesystem::path dir = std::filesystem::path(FALLRECON_TEST_TMP) / "effects_tests";
    std::filesystem::create_directories(dir);
    const std::string file = (dir / "set_effects.json").string();
    std::ofstream(file) << c.dump(2);
    const Case loaded = load_case(file, {"effects.0.friction=0.45", "effects.1.mass_scale=2"});
    const CaseTrial trial = case_trial(loaded);
    EXPECT_DOUBLE_EQ(trial.scene.surfaces.front().material.friction, 0.45);
    const BodyModel plain = case_trial(load_case(file)).body;
    EXPECT_NEAR(trial.body.find_segment("head")->mass_kg, 2.0 * plain.find_segment("head")->mass_kg / 1.1, 1e-12);
    // A bad value from --set is the command line's to fix, named by its key.
    try {
        load_case(file, {"effects.1.mass_scale=0"});
        ADD_FAILURE() << "no InputError";
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), "--set");
        EXPECT_EQ(e.json_path(), "effects.1.mass_scale");
    }
}

TEST(EffectsJson, TheCliExitsWithTwoOnABadEffectAndWritesNothing) {
    const std::filesystem::path dir = std::filesystem::path(FALLRECON_TEST_TMP) / "effects_tests";
    std::filesystem::create_directories(dir);
    const std::filesystem::path file = dir / "bad_effect.json";
    std::ofstream(file) << test::android_case(json::parse(R"([{"type": "segment_contact_off", "segment": "tail"}])")).dump(2);
    const std::filesystem::path out = dir / "bad_effect_out";
    std::filesystem::remove_all(out);
    const std::string command = std::string(FALLRECON_CLI) + " simulate " + file.string() + " --out " + out.string() + " 2>&1";
    FILE* pipe = ::popen(command.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    std::string output;
    char buffer[1024];
    while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) output += buffer;
    const int status = ::pclose(pipe);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 2) << output;
    EXPECT_NE(output.find("/effects/0/segment"), std::string::npos) << output;
    EXPECT_FALSE(std::filesystem::exists(out / "result.json"));
}

}  // namespace
}  // namespace fallrecon
