#pragma once
// What a simulated fall predicts for each measured channel, at the
// channel's own sample times (docs/measured-data.md, "Residuals"):
//  - segment COMs: cubic Hermite interpolation of the trajectory samples
//    (slopes by central differences);
//  - markers: the segment's pose (COM as above, orientation by slerp) and
//    the marker's attachment;
//  - joint angles: fitted per trajectory sample from the segment
//    orientations (BodyKinematics::joint_angles), interpolated like COMs;
//  - force magnitudes on a segment: the sampled contact force, linearly;
//    force components and forces on surfaces are not predicted;
//  - scalars: head_peak_force_N, hic15 and, per segment, peak_force_N
//    and first_contact_time_s (of its contacts with the scene's surfaces),
//    peak_force_rise_time_s (from that first contact to the time of its
//    largest force) and impact_velocity_m_s (its COM speed over the last
//    sample interval before that first contact).
// After the end of a fall that came to rest the final pose holds; after
// any other end (time limit, unstable) nothing is predicted. Times before
// 0 are never predicted. Unpredicted values are NaN.

#include <map>
#include <string>
#include <vector>

#include "body/forward_kinematics.hpp"
#include "fallrecon/measured_data.hpp"
#include "fallrecon/simulation.hpp"

namespace fallrecon::diagnose {

class ModelTrack {
public:
    ModelTrack(const BodyModel& body, const SimulationResult& result);

    // Whether the channel's kind and subject can be predicted at all.
    bool predicts(const MeasuredChannel& channel) const;
    // Values at the given times (NaN where not predicted).
    std::vector<double> predict(const MeasuredChannel& channel, const std::map<std::string, MarkerAttachment>& markers,
                                const std::vector<double>& t_s) const;
    double predict_scalar(const MeasuredChannel& channel) const;

    // Segment poses at time t (empty when t is not predicted).
    std::vector<SegmentState> poses_at(double t_s) const;

    // Time intervals in which any segment has a contact force (from the
    // sampled contact forces; empty when the result has none).
    std::vector<std::pair<double, double>> contact_intervals() const;

    const SimulationResult& result() const { return *result_; }

private:
    // Index i and fraction f with t in [t_i, t_i+1); false when not predicted.
    bool locate(double t, std::size_t& i, double& f) const;
    double hermite(const std::vector<double>& y, std::size_t i, double f) const;
    // Cubic Hermite between samples i and i + 1 at fraction f, slopes by
    // central differences (one-sided at the ends); value(k) is sample k.
    template <class Value>
    double hermite_at(const Value& value, std::size_t i, double f) const {
        const std::size_t n = t_.size();
        if (i + 1 >= n || f == 0.0) return value(i);
        const double h = t_[i + 1] - t_[i];
        auto slope = [&](std::size_t k) {
            const std::size_t a = k == 0 ? 0 : k - 1, b = k + 1 < n ? k + 1 : n - 1;
            return (value(b) - value(a)) / (t_[b] - t_[a]);
        };
        const double m0 = slope(i) * h, m1 = slope(i + 1) * h;
        const double f2 = f * f, f3 = f2 * f;
        return (2 * f3 - 3 * f2 + 1) * value(i) + (f3 - 2 * f2 + f) * m0 + (-2 * f3 + 3 * f2) * value(i + 1) +
               (f3 - f2) * m1;
    }
    const std::vector<double>& joint_series(int dof) const;

    const BodyModel* body_;
    const SimulationResult* result_;
    BodyKinematics kinematics_;
    std::vector<double> t_;
    bool hold_after_end_ = false;
    mutable std::vector<std::vector<double>> joint_angles_;  // dof -> per sample, filled on first use
};

// A channel's display label: "head z", "RASI x", "right_knee flexion", "head |F|", "floor Fz".
std::string channel_label(const MeasuredChannel& channel);

}  // namespace fallrecon::diagnose
