#include "search/diagnose/model_channels.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "io/measured_scalars.hpp"

namespace fallrecon::diagnose {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

Vec3 marker_position(const SegmentState& pose, const Segment& segment, const Vec3& offset) {
    // The offset is from the segment frame's origin; the pose gives the COM.
    return pose.com_m + pose.orientation.toRotationMatrix() * (offset - segment.com_m);
}

}  // namespace

std::string channel_label(const MeasuredChannel& c) {
    switch (c.kind) {
        case ChannelKind::segment_com:
        case ChannelKind::marker: return c.subject + " " + c.component;
        case ChannelKind::joint_angle: return c.subject + " " + c.component;
        case ChannelKind::force: return c.subject + (c.axis < 0 ? " |F|" : " F" + c.component);
        case ChannelKind::scalar: return c.name;
    }
    return c.name;
}

ModelTrack::ModelTrack(const BodyModel& body, const SimulationResult& result)
    : body_(&body), result_(&result), kinematics_(body) {
    for (const TrajectorySample& s : result.trajectory) t_.push_back(s.t_s);
    hold_after_end_ = result.status == TrialStatus::ok;
}

bool ModelTrack::locate(double t, std::size_t& i, double& f) const {
    if (t_.empty() || !(t >= t_.front())) return false;
    if (t >= t_.back()) {
        if (t > t_.back() && !hold_after_end_) return false;
        i = t_.size() - 1;
        f = 0.0;
        return true;
    }
    i = static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
    f = (t - t_[i]) / (t_[i + 1] - t_[i]);
    return true;
}

double ModelTrack::hermite(const std::vector<double>& y, std::size_t i, double f) const {
    return hermite_at([&](std::size_t k) { return y[k]; }, i, f);
}

const std::vector<double>& ModelTrack::joint_series(int dof) const {
    if (joint_angles_.empty()) {
        const int n = kinematics_.dof_count();
        joint_angles_.assign(n, std::vector<double>(t_.size(), kNan));
        std::vector<double> previous;
        for (std::size_t k = 0; k < t_.size(); ++k) {
            previous = kinematics_.joint_angles(result_->trajectory[k].segments, previous);
            for (int d = 0; d < n; ++d) joint_angles_[d][k] = previous[d];
        }
    }
    return joint_angles_[dof];
}

bool ModelTrack::predicts(const MeasuredChannel& c) const {
    switch (c.kind) {
        case ChannelKind::segment_com:
        case ChannelKind::marker:
        case ChannelKind::joint_angle: return true;
        case ChannelKind::force:
            return c.axis < 0 && body_->segment_index(c.subject) >= 0 && !result_->trajectory.empty() &&
                   result_->trajectory.front().contact_force_N.size() == body_->segments.size();
        case ChannelKind::scalar: return measured::is_known_scalar(c.subject);
    }
    return false;
}

std::vector<SegmentState> ModelTrack::poses_at(double t) const {
    std::size_t i = 0;
    double f = 0.0;
    if (!locate(t, i, f)) return {};
    const auto& samples = result_->trajectory;
    std::vector<SegmentState> out = samples[i].segments;
    if (f == 0.0 || i + 1 >= samples.size()) return out;
    for (std::size_t s = 0; s < out.size(); ++s) {
        for (int a = 0; a < 3; ++a)
            out[s].com_m(a) = hermite_at([&](std::size_t k) { return samples[k].segments[s].com_m(a); }, i, f);
        out[s].orientation = samples[i].segments[s].orientation.slerp(f, samples[i + 1].segments[s].orientation);
    }
    return out;
}

std::vector<double> ModelTrack::predict(const MeasuredChannel& c, const std::map<std::string, MarkerAttachment>& markers,
                                        const std::vector<double>& times) const {
    std::vector<double> out(times.size(), kNan);
    if (!predicts(c)) return out;
    const auto& samples = result_->trajectory;
    if (c.kind == ChannelKind::segment_com || c.kind == ChannelKind::force || c.kind == ChannelKind::joint_angle) {
        std::vector<double> y(t_.size());
        int dof = -1;
        if (c.kind == ChannelKind::joint_angle) {
            const std::string name = c.subject + "/" + c.component;
            const auto& names = kinematics_.dof_names();
            dof = static_cast<int>(std::find(names.begin(), names.end(), name) - names.begin());
            if (dof >= static_cast<int>(names.size())) return out;
            y = joint_series(dof);
        } else {
            const int s = body_->segment_index(c.subject);
            if (s < 0) return out;
            for (std::size_t k = 0; k < samples.size(); ++k)
                y[k] = c.kind == ChannelKind::force ? samples[k].contact_force_N[s] : samples[k].segments[s].com_m(c.axis);
        }
        for (std::size_t q = 0; q < times.size(); ++q) {
            std::size_t i = 0;
            double f = 0.0;
            if (!locate(times[q], i, f)) continue;
            out[q] = c.kind == ChannelKind::force ? (i + 1 < y.size() ? (1 - f) * y[i] + f * y[i + 1] : y[i])
                                                  : hermite(y, i, f);
        }
        return out;
    }
    if (c.kind == ChannelKind::marker) {
        const auto it = markers.find(c.subject);
        if (it == markers.end()) return out;
        const int s = body_->segment_index(it->second.segment);
        if (s < 0) return out;
        for (std::size_t q = 0; q < times.size(); ++q) {
            std::size_t i = 0;
            double f = 0.0;
            if (!locate(times[q], i, f)) continue;
            SegmentState pose = samples[i].segments[s];
            if (f > 0.0 && i + 1 < samples.size()) {
                for (int a = 0; a < 3; ++a)
                    pose.com_m(a) = hermite_at([&](std::size_t k) { return samples[k].segments[s].com_m(a); }, i, f);
                pose.orientation = pose.orientation.slerp(f, samples[i + 1].segments[s].orientation);
            }
            out[q] = marker_position(pose, body_->segments[s], it->second.offset_m)(c.axis);
        }
        return out;
    }
    return out;
}

double ModelTrack::predict_scalar(const MeasuredChannel& c) const {
    const SimulationResult& r = *result_;
    if (c.subject == "head_peak_force_N") return r.head_peak_force_N;
    if (c.subject == "hic15") return r.hic15;
    const int s = body_->segment_index(c.component);
    if (s < 0) return kNan;
    double first = INFINITY, peak = 0.0, peak_time = kNan;
    for (const ContactEvent& e : r.contacts) {
        // Contacts with the scene only: a segment touching another is not an impact.
        if (e.segment != c.component || body_->segment_index(e.other) >= 0) continue;
        first = std::min(first, e.t_first_s);
        if (e.peak_force_N > peak) {
            peak = e.peak_force_N;
            peak_time = e.t_peak_s;
        }
    }
    if (c.subject == "peak_force_N") return peak;
    if (!std::isfinite(first)) return kNan;  // never touched: no contact time or speed
    if (c.subject == "first_contact_time_s") return first;
    // From the first touch to the largest force (a force plate's rise time).
    if (c.subject == "peak_force_rise_time_s") return peak_time - first;
    if (c.subject == "impact_velocity_m_s") {
        // The last sample interval ending at or before the first contact.
        std::size_t k = 0;
        while (k + 1 < t_.size() && t_[k + 1] <= first + 1e-12) ++k;
        if (k == 0) return kNan;
        const Vec3 d = r.trajectory[k].segments[s].com_m - r.trajectory[k - 1].segments[s].com_m;
        return d.norm() / (t_[k] - t_[k - 1]);
    }
    return kNan;
}

std::vector<std::pair<double, double>> ModelTrack::contact_intervals() const {
    std::vector<std::pair<double, double>> out;
    const auto& samples = result_->trajectory;
    bool open = false;
    for (std::size_t k = 0; k < samples.size(); ++k) {
        bool touching = false;
        for (double f : samples[k].contact_force_N) touching = touching || f > 0.0;
        if (touching && !open) {
            // The force acted over the step before this sample.
            out.emplace_back(k > 0 ? t_[k - 1] : t_[k], t_[k]);
            open = true;
        } else if (touching) {
            out.back().second = t_[k];
        } else {
            open = false;
        }
    }
    if (open && hold_after_end_) out.back().second = INFINITY;
    return out;
}

}  // namespace fallrecon::diagnose
