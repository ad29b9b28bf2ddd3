// The scalar peak_force_rise_time_s:<segment> (seed 004's "rises to its
// maximum in about 0.05 s"): read from an observations file and predicted
// from a result's contact events as the time from the segment's first
// contact to its largest force.

#include <cmath>

#include <gtest/gtest.h>

#include "body/android_builder.hpp"
#include "fallrecon/error.hpp"
#include "io/measured_scalars.hpp"
#include "search/diagnose/model_channels.hpp"

namespace fallrecon::diagnose {
namespace {

MeasuredChannel read_one(const nlohmann::json& observation) {
    const auto channels = measured::read_scalars_json(nlohmann::json{{"observations", {observation}}}, "obs.json");
    EXPECT_EQ(channels.size(), 1u);
    return channels.front();
}

TEST(RiseTimeScalar, ReadsInSecondsAndMilliseconds) {
    const MeasuredChannel s = read_one({{"name", "peak_force_rise_time_s:right_lower_arm"}, {"value", 0.05}, {"sigma", 0.01}, {"unit", "s"}});
    EXPECT_EQ(s.subject, "peak_force_rise_time_s");
    EXPECT_EQ(s.component, "right_lower_arm");
    EXPECT_DOUBLE_EQ(s.samples.front().value, 0.05);
    const MeasuredChannel ms = read_one({{"name", "peak_force_rise_time_s:head"}, {"value", 50}, {"sigma", 10}, {"unit", "ms"}});
    EXPECT_DOUBLE_EQ(ms.samples.front().value, 0.05);
    EXPECT_DOUBLE_EQ(ms.sigma, 0.01);
    // Per segment: a bare name is an input error.
    EXPECT_THROW(read_one({{"name", "peak_force_rise_time_s"}, {"value", 0.05}, {"sigma", 0.01}}), InputError);
}

TEST(RiseTimeScalar, IsFromTheFirstContactToTheLargestPeak) {
    const BodyModel body = build_android({});
    SimulationResult result;
    result.status = TrialStatus::ok;
    for (int k = 0; k <= 10; ++k) {
        TrajectorySample s;
        s.t_s = 0.1 * k;
        s.segments.resize(body.segments.size());
        result.trajectory.push_back(s);
    }
    // Two contacts of the forearm with the floor: the second is harder. A
    // segment-segment contact earlier (with the head) must not count.
    result.contacts.push_back({"right_lower_arm", "head", 0.10, 0.12, 5000.0, 1.0});
    result.contacts.push_back({"right_lower_arm", "floor", 0.30, 0.34, 800.0, 10.0});
    result.contacts.push_back({"right_lower_arm", "floor", 0.50, 0.57, 1500.0, 20.0});
    const ModelTrack track(body, result);
    const MeasuredChannel rise = read_one({{"name", "peak_force_rise_time_s:right_lower_arm"}, {"value", 0.05}, {"sigma", 0.01}});
    ASSERT_TRUE(track.predicts(rise));
    EXPECT_NEAR(track.predict_scalar(rise), 0.57 - 0.30, 1e-12);
    const MeasuredChannel peak = read_one({{"name", "peak_force_N:right_lower_arm"}, {"value", 1500.0}, {"sigma", 50.0}});
    EXPECT_DOUBLE_EQ(track.predict_scalar(peak), 1500.0);
    // A segment that never touched predicts nothing.
    const MeasuredChannel none = read_one({{"name", "peak_force_rise_time_s:head"}, {"value", 0.05}, {"sigma", 0.01}});
    EXPECT_TRUE(std::isnan(track.predict_scalar(none)));
}

}  // namespace
}  // namespace fallrecon::diagnose
