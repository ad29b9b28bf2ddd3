#include "sim/ellipsoid_shape.hpp"

#include <algorithm>
#include <cmath>

namespace fallrecon {

EllipsoidShape::EllipsoidShape(const btVector3& semi_axes, btScalar margin, const btTransform& pose)
    : semi_axes_(semi_axes), pose_(pose) {
    m_shapeType = CUSTOM_CONVEX_SHAPE_TYPE;
    setMargin(margin);
    const btMatrix3x3& basis = pose_.getBasis();
    aligned_ = true;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) aligned_ = aligned_ && basis[r][c] == (r == c ? 1.0 : 0.0);
}

void EllipsoidShape::setMargin(btScalar margin) {
    const btScalar smallest = std::min({semi_axes_.x(), semi_axes_.y(), semi_axes_.z()});
    const btScalar m = std::clamp(margin, btScalar(0), btScalar(0.5) * smallest);
    btConvexInternalShape::setMargin(m);
    core_ = semi_axes_ - btVector3(m, m, m);
}

// Support of {x : |A^-1 x| <= 1} with A = diag(core) in direction d is
// A^2 d / |A d|.
btVector3 EllipsoidShape::localGetSupportingVertexWithoutMargin(const btVector3& direction) const {
    // Most segments' ellipsoids lie along their link's principal axes: the
    // rotation by the identity is skipped (the same values).
    const btVector3 scaled = (aligned_ ? direction : direction * pose_.getBasis()) * core_;  // A R^T d
    const btScalar length = scaled.length();
    if (!(length > SIMD_EPSILON)) return pose_.getOrigin();
    const btVector3 local = scaled * core_ / length;
    return aligned_ ? local + pose_.getOrigin() : pose_ * local;
}

void EllipsoidShape::batchedUnitVectorGetSupportingVertexWithoutMargin(const btVector3* directions, btVector3* out,
                                                                       int count) const {
    for (int i = 0; i < count; ++i) out[i] = localGetSupportingVertexWithoutMargin(directions[i]);
}

// Exact: the half-extent along world axis i of a rotated ellipsoid is
// sqrt(sum_j (R_ij a_j)^2); the margin adds a sphere.
void EllipsoidShape::getAabb(const btTransform& transform, btVector3& aabb_min, btVector3& aabb_max) const {
    // (A product with the identity gives the same entries, up to the sign
    // of a zero, which the squares below do not see.)
    const btMatrix3x3 r = aligned_ ? transform.getBasis() : transform.getBasis() * pose_.getBasis();
    const btVector3 center = transform * pose_.getOrigin();
    btVector3 half;
    for (int i = 0; i < 3; ++i) {
        const btVector3 row = r.getRow(i) * core_;
        half[i] = row.length() + getMargin();
    }
    aabb_min = center - half;
    aabb_max = center + half;
}

void EllipsoidShape::calculateLocalInertia(btScalar mass, btVector3& inertia) const {
    const btVector3 a2 = semi_axes_ * semi_axes_;
    inertia = btVector3(a2.y() + a2.z(), a2.x() + a2.z(), a2.x() + a2.y()) * (mass / btScalar(5));
}

}  // namespace fallrecon
