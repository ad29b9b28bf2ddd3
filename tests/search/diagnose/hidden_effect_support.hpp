#pragma once
// Datasets with a hidden effect for the diagnosis tests: a short android
// fall (standing on a floor, pushed forward at the central torso, 1 s: the knees touch at 0.52 s, the head at 0.78 s),
// simulated with the effect appended to the case's effects, recorded as
// segment-COM trajectories (2 mm noise) and contact-force magnitudes (20 N)
// at 100 Hz by the synth generator, with a fixed seed.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fallrecon/effects.hpp"
#include "fallrecon/simulation.hpp"
#include "scene/case_json.hpp"
#include "search/diagnose/synthetic_data.hpp"

namespace fallrecon::test {

inline nlohmann::json diagnosis_test_case(double max_time_s = 1.0) {
    nlohmann::json c = nlohmann::json::parse(R"({
      "schema": "fallrecon.case/1",
      "name": "diagnose_test_fall",
      "body": {"builder": "android", "height_m": 1.75, "mass_kg": 75.0, "sex": "male"},
      "scene": {"surfaces": [{"name": "floor", "type": "plane", "point_m": [0, 0, 0], "normal": [0, 0, 1]}]},
      "initial": {"x": 0.0, "y": 0.0, "push": {"segment": "central_torso", "direction": [1, 0, 0], "speed": 1.5}},
      "simulation": {"step_s": 0.004166666666666667, "max_time_s": 1.0}
    })");
    c["simulation"]["max_time_s"] = max_time_s;
    return c;
}

struct HiddenData {
    MeasuredData data;
    SimulationResult result;
};

inline HiddenData hidden_effect_data(nlohmann::json case_json, const nlohmann::json& effect, std::uint64_t seed,
                                     bool forces = true, double rate_hz = 100.0) {
    if (!effect.is_null()) {
        if (!case_json.contains("effects")) case_json["effects"] = nlohmann::json::array();
        case_json["effects"].push_back(effect);
    }
    CaseTrial trial = case_trial(case_from_json(case_json, "hidden"));
    trial.settings.sample_rate_hz = std::max(trial.settings.sample_rate_hz, 1.0 / trial.settings.step_s);
    HiddenData out;
    out.result = simulate(trial.body, trial.scene, trial.initial, trial.settings);
    diagnose::SyntheticOptions options;
    options.rate_hz = rate_hz;
    options.seed = seed;
    const diagnose::SyntheticData s = diagnose::make_synthetic_data(trial.body, out.result, options);
    for (const MeasuredChannel& c : s.trajectory) out.data.channels.push_back(c);
    if (forces)
        for (const MeasuredChannel& c : s.forces) out.data.channels.push_back(c);
    return out;
}

// Only the channels of these segments' COMs along these axes (0 x, 1 y, 2 z).
inline MeasuredData only_channels(const MeasuredData& data, const std::vector<std::string>& segments,
                                  const std::vector<int>& axes) {
    MeasuredData out;
    out.markers = data.markers;
    for (const MeasuredChannel& c : data.channels) {
        if (c.kind != ChannelKind::segment_com) continue;
        if (std::find(segments.begin(), segments.end(), c.subject) == segments.end()) continue;
        if (std::find(axes.begin(), axes.end(), c.axis) == axes.end()) continue;
        out.channels.push_back(c);
    }
    return out;
}

// A pair the data cannot tell apart: a left upper arm x 2.0 seen only
// through the x and z of the midline segments, which the body's mirror
// symmetry makes the same for a heavier right arm.
inline MeasuredData confounded_arm_data(const nlohmann::json& case_json) {
    const nlohmann::json effect = {{"type", "segment_inertia"}, {"segment", "left_upper_arm"}, {"mass_scale", 2.0}};
    const HiddenData hidden = hidden_effect_data(case_json, effect, 21);
    return only_channels(hidden.data, {"head", "neck", "upper_torso", "central_torso", "lower_torso"}, {0, 2});
}

}  // namespace fallrecon::test
