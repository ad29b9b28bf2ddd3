#include "sim/separated_pair_culling.hpp"

#include <algorithm>
#include <cmath>
#include <new>
#include <stdexcept>
#include <utility>

#include <BulletCollision/CollisionDispatch/btConvexConvexAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btConvexPlaneCollisionAlgorithm.h>

#include "sim/ellipsoid_shape.hpp"

namespace fallrecon {
namespace {

// A shape as the separating-axis test sees it: what does not move with the
// collider (kind, core, margin, the shape's own pose in the collider frame)
// is taken once per pair; placed() adds the collider's world transform.
struct AxisShapeModel {
    enum class Kind { none, ellipsoid, box } kind = Kind::none;
    const btCollisionShape* shape = nullptr;
    btTransform in_collider = btTransform::getIdentity();
    btVector3 core{0, 0, 0};  // ellipsoid core semi-axes or box core half extents
    btScalar margin = 0;
    bool aligned = false;  // an ellipsoid whose in_collider rotation is the identity
};

AxisShapeModel axis_shape_model(const btCollisionShape& shape) {
    AxisShapeModel s;
    s.shape = &shape;
    if (shape.getShapeType() == CUSTOM_CONVEX_SHAPE_TYPE) {
        const auto* e = dynamic_cast<const EllipsoidShape*>(&shape);
        if (!e) return s;
        s.kind = AxisShapeModel::Kind::ellipsoid;
        s.in_collider = e->pose();
        s.aligned = e->aligned();
        s.core = e->core_semi_axes();
        s.margin = e->getMargin();
    } else if (shape.getShapeType() == BOX_SHAPE_PROXYTYPE) {
        const auto& box = static_cast<const btBoxShape&>(shape);
        s.kind = AxisShapeModel::Kind::box;
        s.core = box.getHalfExtentsWithoutMargin();
        s.margin = box.getMargin();
    }
    return s;
}

// The shape in the world: its centre, rotation and support extent.
struct AxisShape {
    const AxisShapeModel* model;
    btVector3 center;
    btMatrix3x3 rotation;

    AxisShape(const AxisShapeModel& m, const btTransform& t)
        : model(&m),
          center(m.kind == AxisShapeModel::Kind::box ? t.getOrigin() : t * m.in_collider.getOrigin()),
          rotation(m.kind == AxisShapeModel::Kind::box || m.aligned ? t.getBasis()
                                                                    : t.getBasis() * m.in_collider.getBasis()) {}

    // max over the shape of u . (x - center), for a unit world direction u.
    btScalar extent(const btVector3& u) const {
        const btVector3 local = u * rotation;  // R^T u
        if (model->kind == AxisShapeModel::Kind::ellipsoid) return (local * model->core).length() + model->margin;
        return local.absolute().dot(model->core) + model->margin;
    }
};

// The gap along one unit axis, its sign chosen to point from a to b.
btScalar gap_along(const AxisShape& a, const AxisShape& b, const btVector3& d, btVector3 u) {
    btScalar along = u.dot(d);
    if (along < 0) {
        u = -u;
        along = -along;
    }
    return along - a.extent(u) - b.extent(u);
}

double model_gap(const AxisShapeModel& ma, const btTransform& ta, const AxisShapeModel& mb, const btTransform& tb,
                 double enough) {
    constexpr double nothing = -std::numeric_limits<double>::infinity();
    if (ma.kind == AxisShapeModel::Kind::none || mb.kind == AxisShapeModel::Kind::none) return nothing;
    const AxisShape sa(ma, ta);
    const AxisShape sb(mb, tb);
    const btVector3 d = sb.center - sa.center;
    const btScalar length = d.length();
    if (!(length > SIMD_EPSILON)) return nothing;
    // The centre line first: it separates most pairs of a falling body.
    double best = gap_along(sa, sb, d, d / length);
    if (best > enough) return best;
    // Then the face normals of a box (a slab under or beside a segment) and
    // the principal axes of an ellipsoid (two limbs side by side).
    for (const AxisShape* s : {&sa, &sb}) {
        for (int i = 0; i < 3; ++i) {
            best = std::max(best, static_cast<double>(gap_along(sa, sb, d, s->rotation.getColumn(i))));
            if (best > enough) return best;
        }
    }
    return best;
}

// What the culled algorithms share: Bullet's own algorithm for the pair, to
// which every test not proved apart goes untouched, and the counters.
template <class Inner>
class CulledAlgorithm : public btCollisionAlgorithm {
public:
    btScalar calculateTimeOfImpact(btCollisionObject* body0, btCollisionObject* body1, const btDispatcherInfo& dispatch,
                                   btManifoldResult* result) override {
        return inner_.calculateTimeOfImpact(body0, body1, dispatch, result);
    }

    void getAllContactManifolds(btManifoldArray& manifolds) override { inner_.getAllContactManifolds(manifolds); }

protected:
    template <class... InnerArguments>
    CulledAlgorithm(const btCollisionAlgorithmConstructionInfo& info, SeparationCullingStats* stats,
                    InnerArguments&&... inner)
        : btCollisionAlgorithm(info), inner_(std::forward<InnerArguments>(inner)...), stats_(stats) {}

    void delegate(const btCollisionObjectWrapper* body0, const btCollisionObjectWrapper* body1,
                  const btDispatcherInfo& dispatch, btManifoldResult* result) {
        inner_.processCollision(body0, body1, dispatch, result);
        if (stats_) ++stats_->delegated;
    }

    // A test proved apart: what Bullet's algorithm does after finding
    // nothing, the manifold's points that no longer hold dropped (the
    // convex-plane algorithm refreshes only a manifold that has points).
    void culled(btManifoldResult* result, btPersistentManifold* manifold, bool refresh) {
        result->setPersistentManifold(manifold);
        if (refresh) result->refreshContactPoints();
        if (stats_) ++stats_->culled;
    }

    // Margin for rounding: Bullet's distance is an upper estimate of the
    // true one, the bound a lower one; 0.1 um is far above both rounding
    // errors and far below any contact length.
    static double enough(const btPersistentManifold& manifold, const btManifoldResult& result) {
        return manifold.getContactBreakingThreshold() + result.m_closestPointDistanceThreshold + 1e-7;
    }

    Inner inner_;

private:
    SeparationCullingStats* stats_;
};

class SeparationCulledAlgorithm final : public CulledAlgorithm<btConvexConvexAlgorithm> {
public:
    SeparationCulledAlgorithm(const btCollisionAlgorithmConstructionInfo& info, const btCollisionObjectWrapper* body0,
                              const btCollisionObjectWrapper* body1, btConvexPenetrationDepthSolver* solver,
                              int perturbation_iterations, int perturbation_threshold, SeparationCullingStats* stats)
        : CulledAlgorithm(info, stats, info.m_manifold, info, body0, body1, solver, perturbation_iterations,
                          perturbation_threshold),
          shape0_(axis_shape_model(*body0->getCollisionShape())),
          shape1_(axis_shape_model(*body1->getCollisionShape())),
          may_cull_(info.m_manifold == nullptr) {}

    void processCollision(const btCollisionObjectWrapper* body0, const btCollisionObjectWrapper* body1,
                          const btDispatcherInfo& dispatch, btManifoldResult* result) override {
        // The first call always goes to Bullet, which creates the manifold
        // then (its place in the dispatcher's list orders the solver rows).
        // (A manifold shared from outside is refreshed by its owner, not by
        // Bullet's algorithm: such a pair always goes to Bullet.)
        btPersistentManifold* manifold = const_cast<btPersistentManifold*>(inner_.getManifold());
        if (manifold && may_cull_ && body0->getCollisionShape() == shape0_.shape &&
            body1->getCollisionShape() == shape1_.shape) {
            const double keep = enough(*manifold, *result);
            if (model_gap(shape0_, body0->getWorldTransform(), shape1_, body1->getWorldTransform(), keep) > keep) {
                culled(result, manifold, true);
                return;
            }
        }
        delegate(body0, body1, dispatch, result);
    }

private:
    AxisShapeModel shape0_, shape1_;
    bool may_cull_;
};

// An ellipsoid against a static plane, culled the same way. Bullet's
// btConvexPlaneCollisionAlgorithm takes the shape's support point along the
// plane's inward normal each step and adds a point when it lies within the
// manifold's breaking threshold; every segment is paired with the floor
// plane for the whole fall (its box is infinite), standing 3 m above it or
// not. The plane's normal is itself the separating axis: when the
// ellipsoid's extent along it proves the gap above the threshold, Bullet
// would add nothing, so only its closing refresh is done. (Bullet perturbs
// the shape for more points only for polyhedral shapes, which an ellipsoid
// is not.)
class PlaneSeparationCulledAlgorithm final : public CulledAlgorithm<btConvexPlaneCollisionAlgorithm> {
public:
    PlaneSeparationCulledAlgorithm(const btCollisionAlgorithmConstructionInfo& info, const btCollisionObjectWrapper* body0,
                                   const btCollisionObjectWrapper* body1, bool swapped, int perturbation_iterations,
                                   int perturbation_threshold, SeparationCullingStats* stats)
        : CulledAlgorithm(info, stats, info.m_manifold, info, body0, body1, swapped, perturbation_iterations,
                          perturbation_threshold),
          swapped_(swapped),
          shape_(axis_shape_model(*(swapped ? body1 : body0)->getCollisionShape())) {
        // The manifold, when the algorithm made it (as Bullet's own refresh
        // requires); one shared from outside is never culled.
        if (!info.m_manifold) {
            btManifoldArray manifolds;
            inner_.getAllContactManifolds(manifolds);
            manifold_ = manifolds.size() == 1 ? manifolds[0] : nullptr;
        }
    }

    void processCollision(const btCollisionObjectWrapper* body0, const btCollisionObjectWrapper* body1,
                          const btDispatcherInfo& dispatch, btManifoldResult* result) override {
        const btCollisionObjectWrapper* convex = swapped_ ? body1 : body0;
        const btCollisionObjectWrapper* plane = swapped_ ? body0 : body1;
        if (manifold_ && shape_.kind == AxisShapeModel::Kind::ellipsoid && convex->getCollisionShape() == shape_.shape &&
            plane->getCollisionShape()->getShapeType() == STATIC_PLANE_PROXYTYPE &&
            plane->getWorldTransform() == btTransform::getIdentity()) {
            const auto* surface = static_cast<const btStaticPlaneShape*>(plane->getCollisionShape());
            const btVector3& n = surface->getPlaneNormal();
            const AxisShape ellipsoid(shape_, convex->getWorldTransform());
            const double gap = n.dot(ellipsoid.center) - surface->getPlaneConstant() - ellipsoid.extent(-n);
            if (gap > enough(*manifold_, *result)) {
                culled(result, manifold_, manifold_->getNumContacts() > 0);
                return;
            }
        }
        delegate(body0, body1, dispatch, result);
    }

private:
    bool swapped_;
    AxisShapeModel shape_;
    btPersistentManifold* manifold_ = nullptr;
};

}  // namespace

double separating_axis_gap(const btCollisionShape& a, const btTransform& ta, const btCollisionShape& b,
                           const btTransform& tb, double enough) {
    return model_gap(axis_shape_model(a), ta, axis_shape_model(b), tb, enough);
}

SeparationCullingCreateFunc::SeparationCullingCreateFunc(btCollisionConfiguration& configuration,
                                                         SeparationCullingStats* stats)
    : stats_(stats) {
    // The configuration's own convex-convex create function (Bullet's
    // default configuration returns one for every pair of convex shapes).
    auto* bullet = dynamic_cast<btConvexConvexAlgorithm::CreateFunc*>(
        configuration.getCollisionAlgorithmCreateFunc(CUSTOM_CONVEX_SHAPE_TYPE, CUSTOM_CONVEX_SHAPE_TYPE));
    if (!bullet) throw std::logic_error("separation culling: the configuration has no convex-convex algorithm to wrap");
    penetration_solver_ = bullet->m_pdSolver;
    perturbation_iterations_ = bullet->m_numPerturbationIterations;
    perturbation_threshold_ = bullet->m_minimumPointsPerturbationThreshold;
    // And its convex-plane one (the same object for both orders: Bullet's
    // default configuration tells them apart by m_swapped).
    auto* plane = dynamic_cast<btConvexPlaneCollisionAlgorithm::CreateFunc*>(
        configuration.getCollisionAlgorithmCreateFunc(CUSTOM_CONVEX_SHAPE_TYPE, STATIC_PLANE_PROXYTYPE));
    if (!plane) throw std::logic_error("separation culling: the configuration has no convex-plane algorithm to wrap");
    plane_perturbation_iterations_ = plane->m_numPerturbationIterations;
    plane_perturbation_threshold_ = plane->m_minimumPointsPerturbationThreshold;
}

btCollisionAlgorithm* SeparationCullingCreateFunc::CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& info,
                                                                            const btCollisionObjectWrapper* body0,
                                                                            const btCollisionObjectWrapper* body1) {
    void* memory = info.m_dispatcher1->allocateCollisionAlgorithm(algorithm_size());
    const int type0 = body0->getCollisionShape()->getShapeType(), type1 = body1->getCollisionShape()->getShapeType();
    if (type0 == STATIC_PLANE_PROXYTYPE || type1 == STATIC_PLANE_PROXYTYPE)
        return new (memory) PlaneSeparationCulledAlgorithm(info, body0, body1, type0 == STATIC_PLANE_PROXYTYPE,
                                                           plane_perturbation_iterations_,
                                                           plane_perturbation_threshold_, stats_);
    return new (memory) SeparationCulledAlgorithm(info, body0, body1, penetration_solver_, perturbation_iterations_,
                                                  perturbation_threshold_, stats_);
}

void SeparationCullingCreateFunc::install(btCollisionDispatcher& dispatcher) {
    dispatcher.registerCollisionCreateFunc(CUSTOM_CONVEX_SHAPE_TYPE, CUSTOM_CONVEX_SHAPE_TYPE, this);
    dispatcher.registerCollisionCreateFunc(CUSTOM_CONVEX_SHAPE_TYPE, BOX_SHAPE_PROXYTYPE, this);
    dispatcher.registerCollisionCreateFunc(BOX_SHAPE_PROXYTYPE, CUSTOM_CONVEX_SHAPE_TYPE, this);
    dispatcher.registerCollisionCreateFunc(CUSTOM_CONVEX_SHAPE_TYPE, STATIC_PLANE_PROXYTYPE, this);
    dispatcher.registerCollisionCreateFunc(STATIC_PLANE_PROXYTYPE, CUSTOM_CONVEX_SHAPE_TYPE, this);
}

int SeparationCullingCreateFunc::algorithm_size() {
    return static_cast<int>(std::max(sizeof(SeparationCulledAlgorithm), sizeof(PlaneSeparationCulledAlgorithm)));
}

}  // namespace fallrecon
