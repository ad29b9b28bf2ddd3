#include "sim/body_state.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Geometry>

namespace fallrecon {
namespace {

Vec3 eig(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }
Quat eig(const btQuaternion& q) { return Quat(q.w(), q.x(), q.y(), q.z()); }

}  // namespace

BodyState::BodyState(const BodyModel& body, const MultibodyLayout& layout) : body_(body), layout_(layout) {
    const std::size_t n = layout.links.size() + 1;
    mass_.resize(n);
    inertia_.resize(n);
    const Segment& root = body.segments[layout.root_segment];
    mass_[0] = root.mass_kg;
    const Vec3& ri = layout.segments[layout.root_segment].inertia_diag;
    inertia_[0] = btVector3(ri.x(), ri.y(), ri.z());
    for (std::size_t i = 0; i < layout.links.size(); ++i) {
        mass_[i + 1] = layout.links[i].mass_kg;
        const Vec3& li = layout.links[i].inertia_diag;
        inertia_[i + 1] = btVector3(li.x(), li.y(), li.z());
    }
    omega_.resize(n);
    vel_.resize(n);
    q_.resize(layout.dof_count());
    qdot_.resize(layout.dof_count());
}

void BodyState::update(const btMultiBody& mb, const LinkChain* shared) {
    if (shared && shared->current(mb))
        chain_ = *shared;
    else
        chain_.compute(mb);
    mb.compTreeLinkVelocities(omega_.data(), vel_.data());
    for (int d = 0; d < layout_.dof_count(); ++d) {
        q_[d] = mb.getJointPos(layout_.dof_link[d]);
        qdot_[d] = mb.getJointVel(layout_.dof_link[d]);
    }
}

SegmentState BodyState::segment_state(int segment) const {
    const int index = segment_index(segment);
    SegmentState s;
    s.com_m = eig(chain_.origin(index));
    const Quat link = eig(link_rotation(index));
    s.orientation = Quat(link.toRotationMatrix() * layout_.segments[segment].principal.transpose());
    s.orientation.normalize();
    return s;
}

Vec3 BodyState::segment_velocity(int segment) const { return eig(link_velocity(segment_index(segment))); }
Vec3 BodyState::segment_angular_velocity(int segment) const {
    return eig(link_angular_velocity(segment_index(segment)));
}

double BodyState::kinetic_energy() const {
    double e = 0.0;
    for (std::size_t i = 0; i < mass_.size(); ++i) {
        const btVector3& w = omega_[i];
        e += 0.5 * mass_[i] * vel_[i].length2() +
             0.5 * (inertia_[i].x() * w.x() * w.x() + inertia_[i].y() * w.y() * w.y() + inertia_[i].z() * w.z() * w.z());
    }
    return e;
}

double BodyState::potential_energy(const Vec3& gravity) const {
    double e = 0.0;
    for (std::size_t i = 0; i < mass_.size(); ++i) e -= mass_[i] * gravity.dot(eig(chain_.origin(static_cast<int>(i))));
    return e;
}

Vec3 BodyState::center_of_mass() const {
    Vec3 sum = Vec3::Zero();
    for (std::size_t i = 0; i < mass_.size(); ++i) sum += mass_[i] * eig(chain_.origin(static_cast<int>(i)));
    return sum / total_mass();
}

double BodyState::total_mass() const {
    double m = 0.0;
    for (double x : mass_) m += x;
    return m;
}

double lowest_point_z(const BodyModel& body, const BodyState& state) {
    double lowest = std::numeric_limits<double>::infinity();
    for (std::size_t s = 0; s < body.segments.size(); ++s) {
        const Segment& segment = body.segments[s];
        const Ellipsoid& e = segment.ellipsoid;
        if (!(e.semi_axes_m.minCoeff() > 0.0)) continue;
        const SegmentState pose = state.segment_state(static_cast<int>(s));
        const Mat3 r_seg = pose.orientation.toRotationMatrix();
        const Vec3 angles = e.rotation_deg * (M_PI / 180.0);
        const Mat3 r_ell = (Eigen::AngleAxisd(angles.x(), Vec3::UnitX()) * Eigen::AngleAxisd(angles.y(), Vec3::UnitY()) *
                            Eigen::AngleAxisd(angles.z(), Vec3::UnitZ()))
                               .toRotationMatrix();
        const Mat3 r = r_seg * r_ell;
        const Vec3 center = pose.com_m + r_seg * (e.center_m - segment.com_m);
        const double extent = (r.row(2).transpose().cwiseProduct(e.semi_axes_m)).norm();
        lowest = std::min(lowest, center.z() - extent);
    }
    return lowest;
}

}  // namespace fallrecon
