#include "sim/multibody_bias_forces.hpp"

#include <Eigen/Geometry>

#include "sim/spatial_frames.hpp"

namespace fallrecon {
namespace {

using spatial::force_to_parent;
using spatial::Mat3;
using spatial::Vec3;
using spatial::Vec6;
using spatial::to_eigen;

// Spatial vectors as MultibodyMassMatrix has them: (angular; linear) at a
// body's COM, in the body's frame. X moves a motion vector from the parent
// to the link: angular' = R w, linear' = R v - r x (R w).
Vec6 motion_to_link(const Vec6& m, const Mat3& R, const Vec3& r) {
    Vec6 out;
    out.head<3>() = R * m.head<3>();
    out.tail<3>() = R * m.tail<3>() - r.cross(out.head<3>());
    return out;
}

// m x n for motion vectors.
Vec6 cross_motion(const Vec6& m, const Vec6& n) {
    Vec6 out;
    out.head<3>() = m.head<3>().cross(n.head<3>());
    out.tail<3>() = m.head<3>().cross(n.tail<3>()) + m.tail<3>().cross(n.head<3>());
    return out;
}

// The body's own Newton-Euler force for spatial acceleration a at velocity
// v, with Bullet's optional gyroscopic term and its velocity damping (both
// set by the engine and recorded with the result).
Vec6 body_force(double mass, const Vec3& principal, const Vec6& v, const Vec6& a, const btMultiBody& body) {
    const Vec3 w = v.head<3>(), lin = v.tail<3>();
    const Vec3 Jw = principal.cwiseProduct(w);
    Vec6 f;
    f.head<3>() = principal.cwiseProduct(a.head<3>());
    f.tail<3>() = mass * (a.tail<3>() + w.cross(lin));
    if (body.getUseGyroTerm()) f.head<3>() += w.cross(Jw);
    const double angular_damping = body.getAngularDamping(), linear_damping = body.getLinearDamping();
    if (angular_damping != 0.0) f.head<3>() += Jw * (angular_damping * (1.0 + w.norm()));
    if (linear_damping != 0.0) f.tail<3>() += mass * lin * (linear_damping * (1.0 + lin.norm()));
    return f;
}

}  // namespace

void MultibodyBiasForces::compute(const btMultiBody& body, const MultibodyMassMatrix& mass, const btVector3& gravity,
                                  Eigen::VectorXd& rhs) {
    const int links = body.getNumLinks();
    rhs.setZero(6 + body.getNumDofs());
    world_to_link_.resize(links + 1);
    velocity_.resize(links + 1);
    acceleration_.resize(links + 1);
    force_.resize(links + 1);

    // Gravity enters as an upward acceleration of the frame (Featherstone's
    // device: every body's own force then carries -m g), so only what was
    // applied besides each body's weight needs turning into its frame; in
    // a fall that is nothing on most steps, and the world-to-link rotations
    // are built only when some body has more.
    const bool free_base = !body.isBaseStaticOrKinematic();
    auto other_than_weight = [&](const btVector3& force, double m) { return force - gravity * m; };
    bool applied = free_base && (!other_than_weight(body.getBaseForce(), body.getBaseMass()).isZero() ||
                                 !body.getBaseTorque().isZero());
    for (int i = 0; i < links && !applied; ++i) {
        const btMultibodyLink& link = body.getLink(i);
        applied = !other_than_weight(link.m_appliedForce, link.m_mass).isZero() || !link.m_appliedTorque.isZero();
    }

    // The base: at zero du/dt its COM has no acceleration, which in spatial
    // terms (the velocity field's rate at a fixed point) is -w x v; minus g.
    // A fixed (static or kinematic) base keeps the velocity it is given,
    // with zero spatial acceleration, as in Bullet's pass (the engine's is
    // at rest; its coordinates get no acceleration here).
    const Mat3 R0 = to_eigen(btMatrix3x3(body.getWorldToBaseRot()));
    world_to_link_[0] = R0;
    velocity_[0].head<3>() = R0 * to_eigen(body.getBaseOmega());
    velocity_[0].tail<3>() = R0 * to_eigen(body.getBaseVel());
    acceleration_[0].setZero();
    acceleration_[0].tail<3>() = -(R0 * to_eigen(gravity));
    if (free_base) {
        acceleration_[0].tail<3>() -= velocity_[0].head<3>().cross(velocity_[0].tail<3>());
        force_[0] = body_force(body.getBaseMass(), to_eigen(body.getBaseInertia()), velocity_[0], acceleration_[0], body);
        if (applied) {
            force_[0].head<3>() -= R0 * to_eigen(body.getBaseTorque());
            force_[0].tail<3>() -= R0 * to_eigen(other_than_weight(body.getBaseForce(), body.getBaseMass()));
        }
    } else {
        force_[0].setZero();
    }

    // Outward: velocities and velocity-product accelerations (links are
    // ordered parents first), each link's own force.
    for (int i = 0; i < links; ++i) {
        const btMultibodyLink& link = body.getLink(i);
        const int p = link.m_parent + 1;
        const Mat3& R = mass.link_rotation(i);
        const Vec3& r = mass.link_offset(i);
        Vec6 joint = Vec6::Zero();
        const btScalar* qdot = body.getJointVelMultiDof(i);
        for (int a = 0; a < link.m_dofCount; ++a) joint += mass.dof_axis(link.m_dofOffset + a) * qdot[a];
        velocity_[i + 1] = motion_to_link(velocity_[p], R, r) + joint;
        acceleration_[i + 1] = motion_to_link(acceleration_[p], R, r) + cross_motion(velocity_[i + 1], joint);
        force_[i + 1] = body_force(link.m_mass, to_eigen(link.m_inertiaLocal), velocity_[i + 1], acceleration_[i + 1], body);
        if (applied) {
            world_to_link_[i + 1] = R * world_to_link_[p];
            force_[i + 1].head<3>() -= world_to_link_[i + 1] * to_eigen(link.m_appliedTorque);
            force_[i + 1].tail<3>() -= world_to_link_[i + 1] * to_eigen(other_than_weight(link.m_appliedForce, link.m_mass));
        }
    }

    // Inward: each joint's share, the subtree's force passed to the parent.
    for (int i = links - 1; i >= 0; --i) {
        const btMultibodyLink& link = body.getLink(i);
        const btScalar* torque = link.m_jointTorque;
        for (int a = 0; a < link.m_dofCount; ++a) {
            const int dof = link.m_dofOffset + a;
            rhs[6 + dof] = torque[a] - mass.dof_axis(dof).dot(force_[i + 1]);
        }
        force_[link.m_parent + 1] += force_to_parent(force_[i + 1], mass.link_rotation(i), mass.link_offset(i));
    }
    if (free_base) {
        rhs.head<3>() = -(R0.transpose() * force_[0].head<3>());
        rhs.segment<3>(3) = -(R0.transpose() * force_[0].tail<3>());
    }
}

}  // namespace fallrecon
