#pragma once
// Skips Bullet's GJK for collision pairs that a separating axis proves apart
// (and its convex-plane test for an ellipsoid far above a plane).
//
// The broadphase pairs every two colliders whose boxes overlap; most such
// pairs of a falling body (an arm beside the torso, a thigh above the slab)
// are centimetres apart, and Bullet runs a full GJK on each of them every
// step only to add no contact point: 17 % of a stairwell trial's
// instructions (docs/engine.md). A separating axis bounds the distance from
// below with two support evaluations; when that bound exceeds what Bullet
// would keep (the manifold's breaking threshold), GJK would have added no
// point, so it is skipped and the manifold is refreshed as Bullet does after
// an empty GJK. Anything not proved apart goes to Bullet's own
// btConvexConvexAlgorithm, untouched, which also creates the pair's manifold
// on the first call exactly as before: the contacts, their order and every
// result are bit-identical with and without the culling (tested).

#include <limits>

#include <btBulletCollisionCommon.h>

namespace fallrecon {

// Counters of one world's narrowphase (per trial, recorded with the result).
struct SeparationCullingStats {
    long long culled = 0;     // pair tests answered by the separating axis
    long long delegated = 0;  // pair tests run by Bullet's GJK
};

// A lower bound on the distance between two shapes as GJK sees them (each
// core grown by its margin), from separating axes: the line between the
// centres, the box's face normals, the ellipsoids' principal axes. Handles
// fallrecon's EllipsoidShape and btBoxShape; for any other shape, or when
// the centres coincide, -infinity (nothing proved). Stops as soon as an axis
// proves more than `enough`.
double separating_axis_gap(const btCollisionShape& a, const btTransform& ta, const btCollisionShape& b,
                           const btTransform& tb, double enough = std::numeric_limits<double>::infinity());

// Creates the culling algorithm for a pair; install() registers it with a
// dispatcher for ellipsoid-ellipsoid, ellipsoid-box and ellipsoid-plane
// pairs, wrapping the configuration's own convex-convex and convex-plane
// algorithms (the same penetration solver and perturbation settings; a
// plane is culled along its normal). The configuration's algorithm pool must hold
// the wrapper: btDefaultCollisionConstructionInfo::
// m_customCollisionAlgorithmMaxElementSize >= algorithm_size(). Must outlive
// the dispatcher's pairs.
class SeparationCullingCreateFunc final : public btCollisionAlgorithmCreateFunc {
public:
    SeparationCullingCreateFunc(btCollisionConfiguration& configuration, SeparationCullingStats* stats);
    btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& info,
                                                   const btCollisionObjectWrapper* body0,
                                                   const btCollisionObjectWrapper* body1) override;
    void install(btCollisionDispatcher& dispatcher);
    static int algorithm_size();

private:
    btConvexPenetrationDepthSolver* penetration_solver_;
    int perturbation_iterations_;
    int perturbation_threshold_;
    int plane_perturbation_iterations_;
    int plane_perturbation_threshold_;
    SeparationCullingStats* stats_;
};

}  // namespace fallrecon
