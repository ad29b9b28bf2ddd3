#pragma once
// Reading a btMultiBody's state in body-model terms: world pose and velocity
// of every link (base = index 0, link i = i + 1), segment COMs and
// orientations, joint angles, kinetic and potential energy.

#include <vector>

#include <BulletDynamics/Featherstone/btMultiBody.h>

#include "fallrecon/body_model.hpp"
#include "fallrecon/simulation.hpp"
#include "sim/link_chain.hpp"
#include "sim/multibody_layout.hpp"

namespace fallrecon {

class BodyState {
public:
    BodyState(const BodyModel& body, const MultibodyLayout& layout);

    // Recomputes link poses and velocities from the multibody's state. The
    // poses are copied from `shared` when it is current (the same bits as
    // the walk it replaces), else walked.
    void update(const btMultiBody& mb, const LinkChain* shared = nullptr);

    // World frame, at the link COM.
    btVector3 link_position(int index) const { return chain_.origin(index); }
    btQuaternion link_rotation(int index) const { return chain_.world_to_local(index).inverse(); }
    btVector3 link_velocity(int index) const { return quatRotate(link_rotation(index), vel_[index]); }
    btVector3 link_angular_velocity(int index) const { return quatRotate(link_rotation(index), omega_[index]); }

    static int index_of_link(int link) { return link + 1; }
    int segment_index(int segment) const { return layout_.segments[segment].link + 1; }

    SegmentState segment_state(int segment) const;  // COM and segment-frame orientation, world
    Vec3 segment_velocity(int segment) const;
    Vec3 segment_angular_velocity(int segment) const;

    double kinetic_energy() const;
    double potential_energy(const Vec3& gravity) const;
    Vec3 center_of_mass() const;
    double total_mass() const;

    const std::vector<double>& q() const { return q_; }
    const std::vector<double>& qdot() const { return qdot_; }

private:
    const BodyModel& body_;
    const MultibodyLayout& layout_;
    std::vector<double> mass_;
    std::vector<btVector3> inertia_;
    LinkChain chain_;
    std::vector<btVector3> omega_;
    std::vector<btVector3> vel_;
    std::vector<double> q_;
    std::vector<double> qdot_;
};

// Lowest world z of all segment ellipsoids (exact for ellipsoids).
double lowest_point_z(const BodyModel& body, const BodyState& state);

}  // namespace fallrecon
