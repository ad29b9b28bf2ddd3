// simulation.contact_resolution: every loaded or near contact substepped to
// h * rate <= the setting. On the stairwell a 5 m/s shove drags the feet over
// the slab; under the default rule that contact runs at h * rate 0.44 and the
// friction under it makes the fall depend on the step (docs/engine.md,
// "Resolved contacts").

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "fallrecon/error.hpp"
#include "fallrecon/simulation.hpp"
#include "body/android_builder.hpp"
#include "scene/case_body.hpp"
#include "scene/case_json.hpp"
#include "test_bodies.hpp"

namespace fallrecon {
namespace {

const std::string kStairwell = std::string(FALLRECON_SOURCE_DIR) + "/cases/stairwell/stairwell.json";

// The first 0.3 s of a moderate shove (the feet leave the slab by 0.2 s).
SimulationResult shove(double resolution, double step_s) {
    const Case c = load_case(kStairwell, {"initial.x=0.5", "initial.y=-0.05", "initial.heading_deg=90",
                                          "initial.push.speed=-5.05", "initial.angular_velocity_deg_s.2=0",
                                          "simulation.max_time_s=0.3", "simulation.step_s=" + test::exact(step_s),
                                          "simulation.contact_resolution=" + test::exact(resolution)});
    return simulate(build_case_body(c), c.scene, c.initial, c.settings);
}

TEST(ContactResolution, ResolvedContactsMakeTheShoveIndependentOfTheStep) {
    const double h = 1.0 / 240.0;
    const SimulationResult coarse = shove(0.0, h), coarse_half = shove(0.0, h / 2);
    const SimulationResult resolved = shove(0.05, h), resolved_half = shove(0.05, h / 2);
    for (const SimulationResult* r : {&coarse, &coarse_half, &resolved, &resolved_half})
        ASSERT_EQ(r->status, TrialStatus::time_limit) << r->status_reason;
    // Measured: 4.1 cm under the default rule, 0.06 cm resolved.
    EXPECT_GT(test::largest_final_com_distance(coarse, coarse_half), 0.02);
    EXPECT_LT(test::largest_final_com_distance(resolved, resolved_half), 0.005);
    // The price: substeps while the feet are on the slab.
    EXPECT_GT(resolved.steps, 3 * coarse.steps);
    EXPECT_EQ(resolved.settings.at("contact_resolution"), 0.05);
    EXPECT_EQ(resolved.settings.at("engine.effective_contact_rate_step"), 0.05);
    EXPECT_EQ(coarse.settings.at("engine.effective_contact_rate_step"), coarse.settings.at("engine.contact_rate_step"));
}

TEST(ContactResolution, ANegativeResolutionIsRejectedWithItsPath) {
    try {
        load_case(kStairwell, {"simulation.contact_resolution=-0.1"});
        FAIL() << "accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("simulation.contact_resolution"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(">= 0"), std::string::npos) << e.what();
    }
}

// The android crouched and shoved forward lands its arms on its legs
// (test::crouched_shove). With a contact resolution set, a segment that
// may touch another is resolved like one on a surface: the substeps a
// limb-on-limb contact gets are r / rate of the pair's law, so halving the
// step and the resolution together converges the contact's peak force.
SimulationResult crouched(double resolution, double step_s, bool self_collision) {
    static const BodyModel body = build_android(Subject{});
    SimulationSettings settings;
    settings.step_s = step_s;
    settings.max_time_s = 1.2;
    settings.rest.kinetic_energy_J = -1.0;
    settings.contact_resolution = resolution;
    settings.self_collision = self_collision;
    settings.single_point_contacts = true;
    settings.stop_rows = true;
    return simulate(body, test::floor_scene(), test::crouched_shove(), settings);
}

double largest_segment_pair_peak(const SimulationResult& r, std::string& pair) {
    double peak = 0.0;
    for (const ContactEvent& c : r.contacts)
        if (c.other != "floor" && c.peak_force_N > peak) {
            peak = c.peak_force_N;
            pair = c.segment + "-" + c.other;
        }
    return peak;
}

TEST(ContactResolution, SegmentOnSegmentContactsAreResolvedToo) {
    const double h = 1.0 / 240.0;
    std::string pair_h, pair_half, pair_quarter;
    const SimulationResult coarse = crouched(0.05, h, true);
    const SimulationResult half = crouched(0.025, h / 2, true);
    const SimulationResult quarter = crouched(0.0125, h / 4, true);
    const double f_h = largest_segment_pair_peak(coarse, pair_h);
    const double f_half = largest_segment_pair_peak(half, pair_half);
    const double f_quarter = largest_segment_pair_peak(quarter, pair_quarter);
    std::printf("MEASURED segment-segment peak (h, r) %s %.1f N, (h/2, r/2) %s %.1f N, (h/4, r/4) %s %.1f N; steps %ld %ld %ld\n",
                pair_h.c_str(), f_h, pair_half.c_str(), f_half, pair_quarter.c_str(), f_quarter, coarse.steps, half.steps,
                quarter.steps);
    ASSERT_GT(f_quarter, 500.0);  // the arms did land on the legs
    // Measured 1781, 1925, 2035 N: first order, 7.5 % then 5.4 %.
    EXPECT_LT(std::abs(f_half - f_quarter) / f_quarter, 0.10);
    EXPECT_LT(std::abs(f_half - f_quarter), std::abs(f_h - f_half));
    EXPECT_GT(coarse.settings.at("engine.self_contact_pairs"), 0.0);
    EXPECT_EQ(crouched(0.05, h, false).settings.at("engine.self_contact_pairs"), 0.0);
    EXPECT_EQ(crouched(0.0, h, true).settings.at("engine.self_contact_pairs"), 0.0);
}

}  // namespace
}  // namespace fallrecon
