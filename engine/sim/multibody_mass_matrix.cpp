#include "sim/multibody_mass_matrix.hpp"

#include <Eigen/Geometry>

#include "sim/spatial_frames.hpp"

namespace fallrecon {
namespace {

using Mat3 = Eigen::Matrix3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

using spatial::force_to_parent;
using spatial::to_eigen;

Mat3 cross_matrix(const btVector3& v) {
    Mat3 out;
    out << 0, -v[2], v[1], v[2], 0, -v[0], -v[1], v[0], 0;
    return out;
}

// Spatial motion (angular; linear) at the COM, in the body's frame: the
// kinetic energy is 1/2 V^T I V with this block-diagonal inertia.
Mat6 spatial_inertia(double mass, const btVector3& principal) {
    Mat6 out = Mat6::Zero();
    for (int k = 0; k < 3; ++k) {
        out(k, k) = principal[k];
        out(3 + k, 3 + k) = mass;
    }
    return out;
}

Vec6 motion_axis(const btSpatialMotionVector& axis) {
    Vec6 out;
    out << axis.m_topVec[0], axis.m_topVec[1], axis.m_topVec[2], axis.m_bottomVec[0], axis.m_bottomVec[1],
        axis.m_bottomVec[2];
    return out;
}

// I <- Xᵀ I X for Bullet's parent -> link motion transform
// X = [R 0; -[r]R R] (angular' = R w, linear' = R v - r x (R w); r the
// parent's COM to the link's COM in the link frame). Written as
// X = [1 0; -[r] 1] diag(R, R): the shift by r in the link frame, then the
// rotation of each 3x3 block, about half the work of two dense 6x6 products.
Mat6 to_parent_frame(const Mat6& inertia, const Mat3& R, const Mat3& r_cross) {
    const Mat3 A = inertia.topLeftCorner<3, 3>(), B = inertia.topRightCorner<3, 3>(),
               C = inertia.bottomRightCorner<3, 3>();
    const Mat3 upper_right = B + r_cross * C;
    const Mat3 upper_left = A + r_cross * B.transpose() - upper_right * r_cross;
    Mat6 out;
    out.topLeftCorner<3, 3>() = R.transpose() * upper_left * R;
    out.topRightCorner<3, 3>() = R.transpose() * upper_right * R;
    out.bottomLeftCorner<3, 3>() = out.topRightCorner<3, 3>().transpose();
    out.bottomRightCorner<3, 3>() = R.transpose() * C * R;
    return out;
}

// Written in place: it runs every step (to see whether the tree changed),
// so it allocates nothing once out has its size.
void set_active_parents(const btMultiBody& body, int first_active, std::vector<int>& out) {
    const int n = 6 + body.getNumDofs();
    out.assign(n - first_active, -1);
    auto set = [&](int c, int parent) {
        if (c >= first_active) out[c - first_active] = parent >= first_active ? parent - first_active : -1;
    };
    for (int c = 1; c < 6; ++c) set(c, c - 1);
    const bool free_base = !body.isBaseStaticOrKinematic();
    for (int i = 0; i < body.getNumLinks(); ++i) {
        const btMultibodyLink& link = body.getLink(i);
        int above = free_base ? 5 : -1;  // the nearest coordinate up the tree
        for (int p = link.m_parent; p >= 0; p = body.getLink(p).m_parent)
            if (body.getLink(p).m_dofCount > 0) {
                above = 6 + body.getLink(p).m_dofOffset + body.getLink(p).m_dofCount - 1;
                break;
            }
        for (int a = 0; a < link.m_dofCount; ++a) {
            const int c = 6 + link.m_dofOffset + a;
            set(c, a > 0 ? c - 1 : above);
        }
    }
}

}  // namespace

void MultibodyMassMatrix::update(const btMultiBody& body) {
    const int links = body.getNumLinks();
    const int dofs = body.getNumDofs();
    const int n = 6 + dofs;
    rotation_.resize(links);
    offset_.resize(links);
    composite_.resize(links);
    axes_.resize(body.getNumDofs());
    // Only the tree's pattern is written below; the rest stays zero while
    // the tree is the same.
    const bool free_base = !body.isBaseStaticOrKinematic();
    set_active_parents(body, free_base ? 0 : 6, parent_scratch_);
    if (mass_.rows() != n || parent_scratch_ != active_parent_ || first_active_ != (free_base ? 0 : 6)) {
        mass_.setZero(n, n);
        active_parent_.swap(parent_scratch_);
        first_active_ = free_base ? 0 : 6;
    }

    for (int i = 0; i < links; ++i) {
        const btMultibodyLink& link = body.getLink(i);
        rotation_[i] = to_eigen(btMatrix3x3(link.m_cachedRotParentToThis));
        offset_[i] = Eigen::Vector3d(link.m_cachedRVector[0], link.m_cachedRVector[1], link.m_cachedRVector[2]);
        composite_[i] = spatial_inertia(link.m_mass, link.m_inertiaLocal);
        for (int a = 0; a < link.m_dofCount; ++a) axes_[link.m_dofOffset + a] = motion_axis(link.m_axes[a]);
    }
    Mat6 base = spatial_inertia(body.getBaseMass(), body.getBaseInertia());
    // Composite inertias, leaves first (links are ordered parents first).
    for (int i = links - 1; i >= 0; --i) {
        const btVector3& r = body.getLink(i).m_cachedRVector;
        const Mat6 moved = to_parent_frame(composite_[i], rotation_[i], cross_matrix(r));
        const int parent = body.getLink(i).m_parent;
        if (parent >= 0)
            composite_[parent] += moved;
        else
            base += moved;
    }
    // Base coordinates are world-frame; Bullet's base frame turns them by
    // the world-to-base rotation.
    const Mat3 R0 = to_eigen(btMatrix3x3(body.getWorldToBaseRot()));

    for (int i = 0; i < links; ++i) {
        const btMultibodyLink& link = body.getLink(i);
        for (int a = 0; a < link.m_dofCount; ++a) {
            const int column = 6 + link.m_dofOffset + a;
            Vec6 F = composite_[i] * axes_[link.m_dofOffset + a];
            for (int b = 0; b < link.m_dofCount; ++b) mass_(6 + link.m_dofOffset + b, column) = axes_[link.m_dofOffset + b].dot(F);
            int j = i;
            while (body.getLink(j).m_parent >= 0) {
                F = force_to_parent(F, rotation_[j], offset_[j]);
                j = body.getLink(j).m_parent;
                const btMultibodyLink& up = body.getLink(j);
                for (int b = 0; b < up.m_dofCount; ++b) {
                    const double value = axes_[up.m_dofOffset + b].dot(F);
                    mass_(6 + up.m_dofOffset + b, column) = value;
                    mass_(column, 6 + up.m_dofOffset + b) = value;
                }
            }
            if (free_base) {
                // Into the base frame, then into world coordinates.
                const Vec6 at_base = force_to_parent(F, rotation_[j], offset_[j]);
                Vec6 to_base;
                to_base.head<3>() = R0.transpose() * at_base.head<3>();
                to_base.tail<3>() = R0.transpose() * at_base.tail<3>();
                mass_.block<6, 1>(0, column) = to_base;
                mass_.block<1, 6>(column, 0) = to_base.transpose();
            }
        }
    }

    if (free_base) {
        mass_.topLeftCorner<3, 3>() = R0.transpose() * base.topLeftCorner<3, 3>() * R0;
        mass_.block<3, 3>(0, 3) = R0.transpose() * base.topRightCorner<3, 3>() * R0;
        mass_.block<3, 3>(3, 0) = mass_.block<3, 3>(0, 3).transpose();
        mass_.block<3, 3>(3, 3) = R0.transpose() * base.bottomRightCorner<3, 3>() * R0;
    }
}

}  // namespace fallrecon
