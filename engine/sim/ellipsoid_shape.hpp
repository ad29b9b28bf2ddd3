#pragma once
// An exact ellipsoid collision shape for Bullet.
//
// Bullet has no ellipsoid; a non-uniformly scaled btMultiSphereShape returns
// wrong support points (up to 1.5 cm, measured) and convex hulls are faceted
// and slower. This shape gives Bullet's GJK/EPA and convex-plane code the
// exact support function of an ellipsoid: the "core" ellipsoid with semi-axes
// shrunk by the margin, rounded by the margin, so that core + margin is
// (almost exactly) the requested ellipsoid.

#include <btBulletCollisionCommon.h>

namespace fallrecon {

class EllipsoidShape final : public btConvexInternalShape {
public:
    // semi_axes: the ellipsoid's full semi-axes (m). margin: Bullet's rounding
    // radius, clamped to half the smallest semi-axis. pose: the ellipsoid's
    // centre and axes in the shape's (the link's) frame; built in, rather
    // than through a btCompoundShape, to spare the compound algorithm. The
    // frame's origin (the COM) must lie inside the ellipsoid.
    EllipsoidShape(const btVector3& semi_axes, btScalar margin, const btTransform& pose = btTransform::getIdentity());

    btVector3 localGetSupportingVertexWithoutMargin(const btVector3& direction) const override;
    void batchedUnitVectorGetSupportingVertexWithoutMargin(const btVector3* directions, btVector3* out,
                                                           int count) const override;
    void getAabb(const btTransform& transform, btVector3& aabb_min, btVector3& aabb_max) const override;
    void calculateLocalInertia(btScalar mass, btVector3& inertia) const override;
    void setLocalScaling(const btVector3&) override {}  // scaling would break the exact support
    void setMargin(btScalar margin) override;
    const char* getName() const override { return "FallreconEllipsoid"; }

    const btVector3& semi_axes() const { return semi_axes_; }
    const btVector3& core_semi_axes() const { return core_; }
    const btTransform& pose() const { return pose_; }
    // pose()'s rotation is exactly the identity (most segments: the
    // ellipsoid lies along its link's principal axes).
    bool aligned() const { return aligned_; }

private:
    btVector3 semi_axes_;
    btVector3 core_;
    btTransform pose_;
    bool aligned_ = false;  // pose_'s rotation is exactly the identity
};

}  // namespace fallrecon
