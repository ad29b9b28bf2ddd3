#include "sim/bullet_world.hpp"
#include "sim/fall_constraint_solver.hpp"
#include "sim/implicit_joint_rows.hpp"
#include "sim/link_chain.hpp"

#include <algorithm>
#include <cmath>

#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include "sim/ellipsoid_shape.hpp"
#include "sim/separated_pair_culling.hpp"

namespace fallrecon {
namespace {

constexpr int kSegmentTag = 1;
constexpr int kSurfaceTag = 2;

btVector3 bt(const Vec3& v) { return btVector3(v.x(), v.y(), v.z()); }
btQuaternion bt(const Eigen::Quaterniond& q) { return btQuaternion(q.x(), q.y(), q.z(), q.w()); }

Mat3 xyz_intrinsic(const Vec3& angles_rad) {
    return (Eigen::AngleAxisd(angles_rad.x(), Vec3::UnitX()) * Eigen::AngleAxisd(angles_rad.y(), Vec3::UnitY()) *
            Eigen::AngleAxisd(angles_rad.z(), Vec3::UnitZ()))
        .toRotationMatrix();
}

btTransform bt_transform(const Mat3& rotation, const Vec3& origin) {
    Eigen::Quaterniond q(rotation);
    q.normalize();
    return btTransform(bt(q), bt(origin));
}

double series(double a, double b) {
    if (!(a > 0.0) || !(b > 0.0)) return 0.0;
    return a * b / (a + b);
}

// Rejects segment pairs joined by a joint (the dummy links hide that
// adjacency from Bullet's own parent/child filter) and any pair the
// settings switch off. Owned by the world: no global callback.
class SegmentPairFilter final : public btOverlapFilterCallback {
public:
    SegmentPairFilter(int segments, bool self_collision, bool contacts)
        : n_(segments), self_(self_collision), contacts_(contacts), excluded_(segments * segments, 0) {}
    void exclude(int a, int b) {
        excluded_[a * n_ + b] = 1;
        excluded_[b * n_ + a] = 1;
    }
    bool excluded(int a, int b) const { return excluded_[a * n_ + b] != 0; }
    // A root fixed to the world: contact with the scene could not move it.
    void exclude_from_surfaces(int segment) { world_fixed_ = segment; }

    bool needBroadphaseCollision(btBroadphaseProxy* p0, btBroadphaseProxy* p1) const override {
        const bool groups = (p0->m_collisionFilterGroup & p1->m_collisionFilterMask) != 0 &&
                            (p1->m_collisionFilterGroup & p0->m_collisionFilterMask) != 0;
        if (!groups || !contacts_) return false;
        const ColliderTag a = collider_tag(static_cast<const btCollisionObject*>(p0->m_clientObject));
        const ColliderTag b = collider_tag(static_cast<const btCollisionObject*>(p1->m_clientObject));
        if (a.is_segment && b.is_segment) return self_ && a.index != b.index && !excluded(a.index, b.index);
        if (world_fixed_ >= 0 && (a.is_segment ? a.index : b.index) == world_fixed_) return false;
        return a.is_segment || b.is_segment;
    }

private:
    int n_;
    bool self_;
    bool contacts_;
    std::vector<char> excluded_;
    int world_fixed_ = -1;
};

// The multibody world with one addition: just before the solver runs, every
// contact point gets the pair's exact material (friction, restitution and
// compliance), replacing Bullet's global combination rules (friction
// product, damping sum) without touching Bullet's global callbacks.
class FallDynamicsWorld final : public btMultiBodyDynamicsWorld {
public:
    FallDynamicsWorld(btDispatcher* dispatcher, btBroadphaseInterface* broadphase, FallConstraintSolver* solver,
                      btCollisionConfiguration* configuration, const BulletWorld* owner)
        : btMultiBodyDynamicsWorld(dispatcher, broadphase, solver, configuration), owner_(owner), solver_(solver) {}

    std::function<bool(double)> velocity_step;
    int velocity_steps_by_bullet = 0;
    // Share of the step the position update at its end covers (1: Bullet's
    // semi-implicit Euler; 1/2: the second half of a midpoint step, whose
    // first half drift() took before the step).
    double position_fraction = 1.0;

    void drift(double dt) {
        btMultiBody* body = getNumMultibodies() == 1 ? getMultiBody(0) : nullptr;
        if (!body) return;
        body->stepPositionsMultiDof(dt);
        write_link_poses(*body);
    }

    // Bullet's external-force pass runs forward kinematics, sorts the
    // constraints into islands, prepares the solver and then takes every
    // awake multibody's unconstrained velocity step with its articulated-body
    // algorithm. With a velocity step set, the body is reported asleep to
    // that pass alone (its only use of the state: it skips the step), so
    // that everything else runs as before, and the step is taken here.
    void solveExternalForces(btContactSolverInfo& info) override {
        btMultiBody* body = getNumMultibodies() == 1 ? getMultiBody(0) : nullptr;
        btCollisionObject* flag = body ? sleep_flag(*body) : nullptr;
        if (!velocity_step || !flag) {
            btMultiBodyDynamicsWorld::solveExternalForces(info);
            return;
        }
        const int state = flag->getActivationState();
        flag->forceActivationState(ISLAND_SLEEPING);
        if (shares_chain() && chain_.current(*body)) {
            // The pass opens with forward kinematics, which would walk the
            // chain that the last step's end already wrote into the links
            // (integrateTransforms below). With the body out of the list for
            // the pass it is skipped; the one thing the pass does to an
            // asleep body, clearing its constraint forces, is done here.
            m_multiBodies.resize(0);
            btMultiBodyDynamicsWorld::solveExternalForces(info);
            m_multiBodies.push_back(body);
            body->clearConstraintForces();
        } else {
            btMultiBodyDynamicsWorld::solveExternalForces(info);
        }
        flag->forceActivationState(state);
        if (velocity_step(info.m_timeStep)) {
            solver_->mark_articulated_stale();
            return;
        }
        // Bullet's own step, as its pass takes it.
        ++velocity_steps_by_bullet;
        body->computeAccelerationsArticulatedBodyAlgorithmMultiDof(info.m_timeStep, scratch_r_, scratch_v_, scratch_m_,
                                                                   false, info.m_jointFeedbackInWorldSpace,
                                                                   info.m_jointFeedbackInJointFrame);
    }

    // Bullet predicts every multibody's pose at the step's end into its
    // colliders' interpolation transforms; in Bullet those serve only
    // continuous collision detection (off: the dispatcher is discrete) and
    // debug drawing, so the multibody part is skipped (3 % of a trial's
    // instructions; results bit-identical). Rigid bodies, if any, keep it.
    void predictUnconstraintMotion(btScalar h) override {
        if (owner_->skips_multibody_prediction() && getDispatchInfo().m_dispatchFunc == btDispatcherInfo::DISPATCH_DISCRETE)
            btDiscreteDynamicsWorld::predictUnconstraintMotion(h);
        else btMultiBodyDynamicsWorld::predictUnconstraintMotion(h);
    }

    // Bullet's position step, with the link chain walked once (LinkChain)
    // and written into both the colliders and the links' cached transforms.
    void integrateTransforms(btScalar step) override {
        const btScalar h = step * position_fraction;
        btMultiBody* body = getNumMultibodies() == 1 ? getMultiBody(0) : nullptr;
        if (!shares_chain() || !body || asleep(*body)) {
            btMultiBodyDynamicsWorld::integrateTransforms(h);
            return;
        }
        btDiscreteDynamicsWorld::integrateTransforms(h);
        body->addSplitV();
        if (!body->isPosUpdated()) {
            body->stepPositionsMultiDof(h);
        } else {
            btScalar* delta = const_cast<btScalar*>(body->getVelocityVector());
            delta += 6 + body->getNumDofs() + body->getNumDofs() * body->getNumDofs();
            body->stepPositionsMultiDof(1, 0, delta);
            body->setPosUpdated(false);
        }
        write_link_poses(*body);
        body->substractSplitV();
    }

    // The link chain walked once and written into both the colliders and
    // the links' cached transforms.
    void write_link_poses(btMultiBody& body) {
        chain_.compute(body);
        chain_.set_collider_transforms(body);
        chain_.set_cached_link_transforms(body);
    }

    // The chain at the last step's end (empty before the first step).
    const LinkChain& chain() const { return chain_; }

    void solveConstraints(btContactSolverInfo& info) override {
        btDispatcher* dispatcher = getDispatcher();
        const int manifolds = dispatcher->getNumManifolds();
        const bool single_point = owner_->single_point_contacts();
        for (int m = 0; m < manifolds; ++m) {
            btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(m);
            const ColliderTag a = collider_tag(manifold->getBody0());
            const ColliderTag b = collider_tag(manifold->getBody1());
            const PairMaterial mat = owner_->material(a, b);
            if (single_point) keep_one_point(*manifold);
            // Speculative points the pair cannot reach this step are not
            // solved (Bullet skips points beyond the processing threshold);
            // their impulses are cleared as a solve with zero force would,
            // so recorded contact forces and warm starts hold no stale value.
            const double reachable = owner_->reachable_gap(*manifold, a, b, info.m_timeStep);
            manifold->setContactProcessingThreshold(reachable);
            for (int p = 0; p < manifold->getNumContacts(); ++p) {
                btManifoldPoint& point = manifold->getContactPoint(p);
                if (!(point.getDistance() <= reachable)) {
                    point.m_appliedImpulse = 0;
                    point.m_appliedImpulseLateral1 = 0;
                    point.m_appliedImpulseLateral2 = 0;
                }
                point.m_combinedFriction = mat.friction;
                point.m_combinedRestitution = mat.restitution;
                point.m_combinedRollingFriction = 0;
                point.m_combinedSpinningFriction = 0;
                point.m_combinedContactStiffness1 = mat.stiffness_N_per_m;
                point.m_combinedContactDamping1 = mat.damping_N_s_per_m;
                if (mat.cubic) {
                    // Per point and step from the penetration (contact_laws.hpp), tissue in series.
                    const PointCompliance c = cubic_point_compliance(mat.cubic_law, -point.getDistance(),
                                                                     owner_->penetration_rate(point, a, b), info.m_timeStep);
                    const bool tissue = mat.stiffness_N_per_m > 0.0;
                    point.m_combinedContactStiffness1 =
                        tissue ? series(c.stiffness_N_per_m, mat.stiffness_N_per_m) : c.stiffness_N_per_m;
                    point.m_combinedContactDamping1 =
                        tissue ? series(c.damping_N_s_per_m, mat.damping_N_s_per_m) : c.damping_N_s_per_m;
                }
                point.m_contactPointFlags |= BT_CONTACT_FLAG_CONTACT_STIFFNESS_DAMPING;
                if (single_point) point.m_contactPointFlags |= kSolvedMark;
            }
        }
        btMultiBodyDynamicsWorld::solveConstraints(info);
    }

private:
    // Marks the points this world has solved, so that the next step can
    // tell the point the narrowphase has just added or updated (unmarked:
    // Bullet builds it anew) from the points the manifold merely kept.
    static constexpr int kSolvedMark = 1 << 20;

    // Leaves the manifold with one point: the narrowphase's point of this
    // step (the exact closest points of two ellipsoids, or of an ellipsoid
    // and a plane or box), or, when it added none, the deepest kept point;
    // the lowest index among equals. The pair's impulses of the last step,
    // summed over its points, warm-start that point, so the solve starts
    // from the pair's load whichever point carried it.
    static void keep_one_point(btPersistentManifold& manifold) {
        const int n = manifold.getNumContacts();
        if (n < 2) return;
        auto fresh = [&](int p) { return (manifold.getContactPoint(p).m_contactPointFlags & kSolvedMark) == 0; };
        int keep = 0;
        for (int p = 1; p < n; ++p) {
            const bool better_kind = fresh(p) && !fresh(keep);
            const bool same_kind = fresh(p) == fresh(keep);
            if (better_kind || (same_kind && manifold.getContactPoint(p).getDistance() <
                                                 manifold.getContactPoint(keep).getDistance()))
                keep = p;
        }
        btScalar normal = 0, lateral1 = 0, lateral2 = 0;
        for (int p = 0; p < n; ++p) {
            const btManifoldPoint& point = manifold.getContactPoint(p);
            normal += point.m_appliedImpulse;
            lateral1 += point.m_appliedImpulseLateral1;
            lateral2 += point.m_appliedImpulseLateral2;
        }
        // removeContactPoint moves the last point into the freed slot.
        while (manifold.getNumContacts() > 1) {
            const int last = manifold.getNumContacts() - 1;
            if (last != keep) {
                manifold.removeContactPoint(last);
            } else {
                manifold.removeContactPoint(0);
                keep = 0;
            }
        }
        btManifoldPoint& kept = manifold.getContactPoint(0);
        kept.m_appliedImpulse = normal;
        kept.m_appliedImpulseLateral1 = lateral1;
        kept.m_appliedImpulseLateral2 = lateral2;
    }

    bool shares_chain() const { return owner_->shares_link_chain(); }
    // Bullet's test: any collider of the body asleep.
    static bool asleep(const btMultiBody& body) {
        if (body.getBaseCollider() && body.getBaseCollider()->getActivationState() == ISLAND_SLEEPING) return true;
        for (int i = 0; i < body.getNumLinks(); ++i)
            if (body.getLink(i).m_collider && body.getLink(i).m_collider->getActivationState() == ISLAND_SLEEPING)
                return true;
        return false;
    }

    // The collider whose sleeping state Bullet's pass reads first.
    static btCollisionObject* sleep_flag(btMultiBody& body) {
        if (body.getBaseCollider()) return body.getBaseCollider();
        for (int i = 0; i < body.getNumLinks(); ++i)
            if (body.getLink(i).m_collider) return body.getLink(i).m_collider;
        return nullptr;
    }

    const BulletWorld* owner_;
    FallConstraintSolver* solver_;
    btAlignedObjectArray<btScalar> scratch_r_;
    btAlignedObjectArray<btVector3> scratch_v_;
    btAlignedObjectArray<btMatrix3x3> scratch_m_;
    LinkChain chain_;
};

// Bullet's default pools hold 4096 manifolds and 4096 collision algorithms
// (about 4 MB, every element touched when the pool is built), sized for
// games with thousands of objects; a trial has a few hundred pairs at most
// and builds a fresh world. Past the pool Bullet allocates from the heap, so
// the size changes no result, only the set-up cost of each trial.
btDefaultCollisionConstructionInfo small_pools() {
    btDefaultCollisionConstructionInfo info;
    info.m_defaultMaxPersistentManifoldPoolSize = 256;
    info.m_defaultMaxCollisionAlgorithmPoolSize = 256;
    info.m_customCollisionAlgorithmMaxElementSize = SeparationCullingCreateFunc::algorithm_size();
    return info;
}

}  // namespace

ColliderTag collider_tag(const btCollisionObject* object) {
    if (!object) return {};
    if (object->getUserIndex2() == kSegmentTag) return {true, object->getUserIndex()};
    if (object->getUserIndex2() == kSurfaceTag) return {false, object->getUserIndex()};
    return {};
}

struct BulletWorld::Impl {
    const BodyModel& body;
    const Scene& scene;
    SimulationSettings settings;
    EngineConstants constants;
    btDefaultCollisionConfiguration configuration{small_pools()};
    SeparationCullingStats culling_stats;
    SeparationCullingCreateFunc culling{configuration, &culling_stats};  // outlives the dispatcher's pairs
    btCollisionDispatcher dispatcher{&configuration};
    btDbvtBroadphase broadphase;
    FallConstraintSolver solver;
    SegmentPairFilter filter;
    std::unique_ptr<FallDynamicsWorld> world;
    std::unique_ptr<btMultiBody> multibody;
    std::vector<std::unique_ptr<btCollisionShape>> shapes;
    std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
    std::vector<std::unique_ptr<btCollisionObject>> statics;
    std::vector<std::unique_ptr<btMultiBodyConstraint>> limits;
    std::unique_ptr<ImplicitJointRows> joint_rows;
    std::vector<const btConvexShape*> segment_core_shape;   // per segment, null if none
    std::vector<btTransform> segment_shape_in_segment;      // link (shape) frame in the segment frame

    Impl(const BodyModel& b, const Scene& s, const SimulationSettings& st, const EngineConstants& c)
        : body(b), scene(s), settings(st), constants(c),
          filter(static_cast<int>(b.segments.size()), st.self_collision, st.contacts) {}

    ~Impl() {
        if (!world) return;
        for (auto& limit : limits) world->removeMultiBodyConstraint(limit.get());
        if (joint_rows) world->removeMultiBodyConstraint(joint_rows.get());
        for (auto& collider : colliders) world->removeCollisionObject(collider.get());
        for (auto& object : statics) world->removeCollisionObject(object.get());
        if (multibody) world->removeMultiBody(multibody.get());
        limits.clear();
        world.reset();
    }
};

BulletWorld::BulletWorld(const BodyModel& body, const MultibodyLayout& layout, const Scene& scene,
                         const SimulationSettings& settings, const EngineConstants& constants)
    : impl_(std::make_unique<Impl>(body, scene, settings, constants)) {
    Impl& w = *impl_;
    if (constants.cull_separated_pairs) w.culling.install(w.dispatcher);
    w.broadphase.getOverlappingPairCache()->setOverlapFilterCallback(&w.filter);
    w.world = std::make_unique<FallDynamicsWorld>(&w.dispatcher, &w.broadphase, &w.solver, &w.configuration, this);
    w.world->setGravity(bt(scene.gravity_m_s2));

    btContactSolverInfo& info = w.world->getSolverInfo();
    info.m_numIterations = settings.solver_iterations;
    info.m_erp = constants.erp;
    info.m_erp2 = constants.erp2;
    info.m_globalCfm = constants.global_cfm;
    info.m_splitImpulse = 0;  // multibody contacts ignore it anyway
    info.m_restitutionVelocityThreshold = constants.restitution_velocity_threshold_m_s;
    info.m_timeStep = settings.step_s;
    info.m_leastSquaresResidualThreshold = constants.solver_residual_threshold;

    // --- the multibody ------------------------------------------------------
    const int root = layout.root_segment;
    const Segment& root_segment = body.segments[root];
    const int n_links = static_cast<int>(layout.links.size());
    const bool fixed_base = body.base == BaseType::fixed;
    w.multibody = std::make_unique<btMultiBody>(n_links, root_segment.mass_kg, bt(layout.segments[root].inertia_diag),
                                                fixed_base, false);
    if (fixed_base) w.filter.exclude_from_surfaces(root);
    btMultiBody& mb = *w.multibody;
    multibody_ = &mb;
    for (int i = 0; i < n_links; ++i) {
        const LinkSpec& link = layout.links[i];
        mb.setupRevolute(i, link.mass_kg, bt(link.inertia_diag), link.parent_link, bt(link.rot_parent_to_this),
                         bt(link.axis), bt(link.parent_com_to_pivot), bt(link.pivot_to_com), true);
    }
    mb.finalizeMultiDof();
    mb.setLinearDamping(0);
    mb.setAngularDamping(0);
    mb.setMaxCoordinateVelocity(constants.max_coordinate_velocity_rad_s);
    mb.setMaxAppliedImpulse(constants.max_applied_impulse_N_s);
    mb.setUseGyroTerm(true);
    mb.useRK4Integration(constants.use_rk4);
    mb.setCanSleep(false);
    mb.setHasSelfCollision(settings.self_collision && settings.contacts);
    w.world->addMultiBody(&mb);
    if (constants.implicit_joint_rows && !layout.dof_link.empty()) {
        w.joint_rows = std::make_unique<ImplicitJointRows>(&mb, layout.dof_link);
        w.joint_rows->set_eliminated(constants.eliminate_joint_rows);
        // The elimination rewrites the contact rows after Bullet's setup; it
        // assumes no impulse was applied there (articulated warm starting,
        // SOLVER_USE_ARTICULATED_WARMSTARTING, is off in this world).
        if (constants.eliminate_joint_rows) w.solver.eliminate(w.joint_rows.get(), &mb);
        w.solver.set_direct_contact_rows(constants.direct_contact_rows);
        w.solver.set_row_space_iterations(constants.row_space_iterations);
        w.world->addMultiBodyConstraint(w.joint_rows.get());
    }

    // --- colliders: one exact ellipsoid per segment ---------------------------
    const int n_segments = static_cast<int>(body.segments.size());
    w.segment_core_shape.assign(n_segments, nullptr);
    w.segment_shape_in_segment.assign(n_segments, btTransform::getIdentity());
    for (int s = 0; s < n_segments; ++s) {
        const Segment& segment = body.segments[s];
        const Ellipsoid& e = segment.ellipsoid;
        if (!(e.semi_axes_m.minCoeff() > 0.0) || !segment.collides) continue;
        const Mat3 ell_rotation = xyz_intrinsic(e.rotation_deg * (M_PI / 180.0));
        const SegmentLinkFrame& frame = layout.segments[s];
        const Mat3 in_link_rotation = frame.principal.transpose() * ell_rotation;
        const Vec3 in_link_offset = frame.principal.transpose() * (e.center_m - segment.com_m);
        auto ellipsoid = std::make_unique<EllipsoidShape>(bt(e.semi_axes_m), constants.collision_margin_m,
                                                          bt_transform(in_link_rotation, in_link_offset));
        btCollisionShape* shape = ellipsoid.get();
        w.segment_core_shape[s] = ellipsoid.get();
        w.segment_shape_in_segment[s] = bt_transform(frame.principal, segment.com_m);  // the link frame
        w.shapes.push_back(std::move(ellipsoid));

        auto collider = std::make_unique<btMultiBodyLinkCollider>(&mb, frame.link);
        collider->setCollisionShape(shape);
        collider->setUserIndex(s);
        collider->setUserIndex2(kSegmentTag);
        // Bullet's own rules, for the record (the solver hook replaces them
        // with PairMaterial): friction is multiplied (1.0 here keeps the
        // surface's), restitution multiplied, stiffness in series, damping
        // summed.
        collider->setFriction(1.0);
        collider->setRestitution(0.0);
        collider->setRollingFriction(0.0);
        if (segment.contact)
            collider->setContactStiffnessAndDamping(segment.contact->stiffness_N_per_m, segment.contact->damping_N_s_per_m);
        else
            collider->setContactStiffnessAndDamping(1e12, 0.0);
        collider->setActivationState(DISABLE_DEACTIVATION);
        if (frame.link < 0)
            mb.setBaseCollider(collider.get());
        else
            mb.getLink(frame.link).m_collider = collider.get();
        w.colliders.push_back(std::move(collider));
    }

    // --- static scene -----------------------------------------------------------
    for (std::size_t i = 0; i < scene.surfaces.size(); ++i) {
        const Surface& surface = scene.surfaces[i];
        std::unique_ptr<btCollisionShape> shape;
        btTransform pose = btTransform::getIdentity();
        if (surface.type == SurfaceType::plane) {
            const Vec3 n = surface.normal.normalized();
            shape = std::make_unique<btStaticPlaneShape>(bt(n), n.dot(surface.center_m));
        } else {
            const Vec3 half = 0.5 * surface.size_m;
            auto box = std::make_unique<btBoxShape>(bt(half));
            box->setMargin(std::min(constants.box_margin_m, 0.25 * half.minCoeff()));
            shape = std::move(box);
            pose = bt_transform(xyz_intrinsic(surface.rotation_rad), surface.center_m);
        }
        auto object = std::make_unique<btCollisionObject>();
        object->setCollisionShape(shape.get());
        object->setWorldTransform(pose);
        object->setUserIndex(static_cast<int>(i));
        object->setUserIndex2(kSurfaceTag);
        object->setFriction(surface.material.friction);
        object->setRestitution(surface.material.restitution);
        object->setContactStiffnessAndDamping(surface.material.stiffness_N_per_m, surface.material.damping_N_s_per_m);
        w.world->addCollisionObject(object.get(), btBroadphaseProxy::StaticFilter,
                                    btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
        w.shapes.push_back(std::move(shape));
        w.statics.push_back(std::move(object));
    }

    // --- self-collision exclusions ------------------------------------------------
    for (const Joint& joint : body.joints) {
        const int a = body.segment_index(joint.parent);
        const int b = body.segment_index(joint.child);
        if (a >= 0 && b >= 0) {
            w.filter.exclude(a, b);
            excluded_pairs_.emplace_back(std::min(a, b), std::max(a, b));
        }
    }
    // Pairs already interpenetrating when standing: the model's ellipsoids
    // overlap there by construction, so contact between them is not
    // physical. Exact distance by GJK/EPA on the same shapes.
    for (int a = 0; a < n_segments; ++a) {
        for (int b = a + 1; b < n_segments; ++b) {
            if (!w.segment_core_shape[a] || !w.segment_core_shape[b] || w.filter.excluded(a, b)) continue;
            btVoronoiSimplexSolver simplex;
            btGjkEpaPenetrationDepthSolver epa;
            btGjkPairDetector detector(w.segment_core_shape[a], w.segment_core_shape[b], &simplex, &epa);
            btGjkPairDetector::ClosestPointInput input;
            input.m_transformA =
                btTransform(btQuaternion::getIdentity(), bt(body.segments[a].origin_m)) * w.segment_shape_in_segment[a];
            input.m_transformB =
                btTransform(btQuaternion::getIdentity(), bt(body.segments[b].origin_m)) * w.segment_shape_in_segment[b];
            btPointCollector output;
            detector.getClosestPoints(input, output, nullptr);
            if (output.m_hasResult && output.m_distance < -constants.standing_overlap_tolerance_m) {
                w.filter.exclude(a, b);
                excluded_pairs_.emplace_back(a, b);
            }
        }
    }

    // The broadphase pairs a proxy the moment it is added, so the colliders
    // go in only once the filter knows every exclusion.
    for (auto& collider : w.colliders) {
        const int s = collider->getUserIndex();
        const Vec3 origin = body.segments[s].origin_m;
        collider->setWorldTransform(btTransform(btQuaternion::getIdentity(), bt(origin + body.segments[s].com_m)));
        w.world->addCollisionObject(collider.get(), btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
    }

    // --- joint-limit backstop ----
    // A btMultiBodyConstraint is solved only in the island of its link's
    // collider, so the dummy links get a collider that collides with
    // nothing (group and mask 0): a 1 mm sphere never paired.
    if (settings.joint_limits && constants.joint_limit_backstop) {
        auto point = std::make_unique<btSphereShape>(0.001);
        for (int i = 0; i < n_links; ++i) {
            if (mb.getLink(i).m_collider) continue;
            auto collider = std::make_unique<btMultiBodyLinkCollider>(&mb, i);
            collider->setCollisionShape(point.get());
            collider->setActivationState(DISABLE_DEACTIVATION);
            w.world->addCollisionObject(collider.get(), 0, 0);
            mb.getLink(i).m_collider = collider.get();
            w.colliders.push_back(std::move(collider));
        }
        w.shapes.push_back(std::move(point));
    }
    if (settings.joint_limits && constants.joint_limit_backstop) {
        for (int d = 0; d < layout.dof_count(); ++d) {
            const Dof& dof = body.joints[layout.dof_joint[d]].dofs[layout.dof_in_joint[d]];
            const double beyond = dof.law.stop.ramp_rad + constants.backstop_beyond_ramp_rad;
            auto limit = std::make_unique<btMultiBodyJointLimitConstraint>(&mb, layout.dof_link[d], dof.range.lower_rad - beyond,
                                                                           dof.range.upper_rad + beyond);
            limit->setMaxAppliedImpulse(constants.max_applied_impulse_N_s);
            w.world->addMultiBodyConstraint(limit.get());
            w.limits.push_back(std::move(limit));
        }
    }
}

BulletWorld::~BulletWorld() = default;

btMultiBodyDynamicsWorld& BulletWorld::world() { return *impl_->world; }

ImplicitJointRows* BulletWorld::joint_rows() { return impl_->joint_rows.get(); }
int BulletWorld::joint_rows_unsolved() const { return impl_->solver.unsolved_steps(); }
int BulletWorld::stop_rows_unsolved() const { return impl_->solver.unsolved_stop_steps(); }

void BulletWorld::step(double h) { impl_->world->stepSimulation(h, 0, h); }

void BulletWorld::set_midpoint(bool on) {
    impl_->world->position_fraction = on ? 0.5 : 1.0;
    impl_->solver.set_position_fraction(on ? 0.5 : 1.0);
}

void BulletWorld::drift(double dt) { impl_->world->drift(dt); }

void BulletWorld::set_velocity_step(std::function<bool(double)> step) { impl_->world->velocity_step = std::move(step); }

void BulletWorld::refresh_articulated_caches() { impl_->solver.refresh_articulated(); }

void BulletWorld::set_segment_motion(const std::vector<SegmentMotion>& motion) { segment_motion_ = motion; }

Vec3 BulletWorld::velocity_at(ColliderTag t, const btVector3& p) const {
    if (!t.is_segment || t.index < 0 || t.index >= static_cast<int>(segment_motion_.size())) return Vec3::Zero();
    const SegmentMotion& m = segment_motion_[t.index];
    return m.velocity + m.angular_velocity.cross(Vec3(p.x(), p.y(), p.z()) - m.com);
}

double BulletWorld::penetration_rate(const btManifoldPoint& point, ColliderTag a, ColliderTag b) const {
    const Vec3 relative = velocity_at(a, point.getPositionWorldOnA()) - velocity_at(b, point.getPositionWorldOnB());
    const btVector3& n = point.m_normalWorldOnB;  // from B toward A
    return -relative.dot(Vec3(n.x(), n.y(), n.z()));
}

bool BulletWorld::skips_multibody_prediction() const { return impl_->constants.skip_multibody_prediction; }
bool BulletWorld::shares_link_chain() const { return impl_->constants.share_link_chain; }
bool BulletWorld::single_point_contacts() const { return impl_->settings.single_point_contacts; }
const LinkChain* BulletWorld::link_chain() const {
    const LinkChain& chain = impl_->world->chain();
    return shares_link_chain() && !chain.empty() ? &chain : nullptr;
}

double BulletWorld::reachable_gap(const btPersistentManifold& manifold, ColliderTag a, ColliderTag b, double h) const {
    const double factor = impl_->constants.speculative_reach_factor;
    if (!(factor > 0.0) || segment_motion_.empty()) return BT_LARGE_FLOAT;
    double fastest = 0.0;
    for (int p = 0; p < manifold.getNumContacts(); ++p) {
        const btManifoldPoint& point = manifold.getContactPoint(p);
        const Vec3 relative = velocity_at(a, point.getPositionWorldOnA()) - velocity_at(b, point.getPositionWorldOnB());
        fastest = std::max(fastest, relative.norm());
    }
    return factor * fastest * h + impl_->constants.speculative_reach_slack_m;
}

PairMaterial BulletWorld::material(ColliderTag a, ColliderTag b) const {
    const Impl& w = *impl_;
    if (!a.is_segment) std::swap(a, b);
    PairMaterial m;
    auto tissue = [&](int segment) -> std::optional<ContactCompliance> {
        if (segment < 0 || segment >= static_cast<int>(w.body.segments.size())) return std::nullopt;
        return w.body.segments[segment].contact;
    };
    if (a.is_segment && b.is_segment) {
        auto side = [&](int s) {
            const auto t = tissue(s);
            return t ? *t
                     : ContactCompliance{w.constants.body_contact_stiffness_N_per_m,
                                         w.constants.body_contact_damping_N_s_per_m};
        };
        const ContactCompliance ca = side(a.index);
        const ContactCompliance cb = side(b.index);
        m.friction = w.constants.body_contact_friction;
        m.stiffness_N_per_m = series(ca.stiffness_N_per_m, cb.stiffness_N_per_m);
        m.damping_N_s_per_m = series(ca.damping_N_s_per_m, cb.damping_N_s_per_m);
        return m;
    }
    if (b.index < 0 || b.index >= static_cast<int>(w.scene.surfaces.size())) return m;
    const SurfaceMaterial& surface = w.scene.surfaces[b.index].material;
    m.friction = surface.friction;
    m.restitution = surface.restitution;
    m.stiffness_N_per_m = surface.stiffness_N_per_m;
    m.damping_N_s_per_m = surface.damping_N_s_per_m;
    if (surface.law == ContactLawType::cubic) {
        m.cubic = true;
        m.cubic_law = {surface.cubic_stiffness_N_per_m3, surface.cubic_damping_s_per_m};
        const auto t = tissue(a.index);
        m.stiffness_N_per_m = t ? t->stiffness_N_per_m : 0.0;
        m.damping_N_s_per_m = t ? t->damping_N_s_per_m : 0.0;
        return m;
    }
    if (const auto t = tissue(a.index)) {
        m.stiffness_N_per_m = series(m.stiffness_N_per_m, t->stiffness_N_per_m);
        m.damping_N_s_per_m = series(m.damping_N_s_per_m, t->damping_N_s_per_m);
    }
    return m;
}

void BulletWorld::record_settings(std::map<std::string, double>& numbers,
                                  std::map<std::string, std::string>& text) const {
    const Impl& w = *impl_;
    const btContactSolverInfo& info = w.world->getSolverInfo();
    const btMultiBody& mb = *w.multibody;
    numbers["bullet.version"] = btGetVersion();
    numbers["bullet.double_precision"] = sizeof(btScalar) == 8 ? 1 : 0;
    numbers["bullet.solver_iterations"] = info.m_numIterations;
    numbers["bullet.erp"] = info.m_erp;
    numbers["bullet.erp2"] = info.m_erp2;
    numbers["bullet.global_cfm"] = info.m_globalCfm;
    numbers["bullet.friction_erp"] = info.m_frictionERP;
    numbers["bullet.friction_cfm"] = info.m_frictionCFM;
    numbers["bullet.split_impulse"] = info.m_splitImpulse;
    numbers["bullet.sor"] = info.m_sor;
    numbers["bullet.linear_slop"] = info.m_linearSlop;
    numbers["bullet.warmstarting_factor"] = info.m_warmstartingFactor;
    numbers["bullet.articulated_warmstarting_factor"] = info.m_articulatedWarmstartingFactor;
    numbers["bullet.restitution_velocity_threshold_m_s"] = info.m_restitutionVelocityThreshold;
    numbers["bullet.least_squares_residual_threshold"] = info.m_leastSquaresResidualThreshold;
    numbers["bullet.solver_mode"] = info.m_solverMode;
    numbers["bullet.two_friction_directions"] = (info.m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS) ? 1 : 0;
    numbers["bullet.contact_breaking_threshold_factor"] = gContactBreakingThreshold;
    numbers["multibody.linear_damping"] = mb.getLinearDamping();
    numbers["multibody.angular_damping"] = mb.getAngularDamping();
    numbers["multibody.max_coordinate_velocity_rad_s"] = mb.getMaxCoordinateVelocity();
    numbers["multibody.max_applied_impulse_N_s"] = mb.getMaxAppliedImpulse();
    numbers["multibody.use_gyro_term"] = mb.getUseGyroTerm() ? 1 : 0;
    numbers["multibody.can_sleep"] = 0;
    numbers["multibody.rk4"] = mb.isUsingRK4Integration() ? 1 : 0;
    numbers["multibody.links"] = mb.getNumLinks();
    numbers["multibody.dofs"] = mb.getNumDofs();
    numbers["multibody.dummy_link_mass_kg"] = w.constants.dummy.mass_kg;
    numbers["multibody.dummy_link_inertia_kg_m2"] = w.constants.dummy.inertia_kg_m2;
    numbers["multibody.joint_limit_backstop"] = w.limits.empty() ? 0 : 1;
    numbers["multibody.implicit_joint_rows"] = w.joint_rows ? 1 : 0;
    numbers["multibody.joint_rows_eliminated"] = w.joint_rows && w.joint_rows->eliminated() ? 1 : 0;
    numbers["multibody.contact_rows_built_directly"] =
        w.joint_rows && w.joint_rows->eliminated() && w.solver.direct_contact_rows() ? 1 : 0;
    // (Sub)steps whose contact rows Bullet built and the solver rewrote
    // instead (a case the direct rows do not cover); 0 in every bundled case.
    numbers["multibody.contact_rows_rewritten_steps"] = w.solver.rewritten_steps();
    // (Sub)steps whose contact iterations ran in row space.
    numbers["solver.row_space_iterations"] = w.constants.row_space_iterations ? 1 : 0;
    numbers["solver.row_space_steps"] = w.solver.row_space_steps();
    // Hard-stop rows solved, summed over the (sub)steps (simulation.stop_rows).
    numbers["solver.stop_rows_solved"] = static_cast<double>(w.solver.stop_rows_built());
    numbers["collision.ellipsoid_margin_m"] = w.constants.collision_margin_m;
    numbers["collision.box_margin_m"] = w.constants.box_margin_m;
    numbers["multibody.velocity_step_by_engine"] = w.world->velocity_step ? 1 : 0;
    numbers["multibody.velocity_steps_by_bullet"] = w.world->velocity_steps_by_bullet;
    numbers["bullet.multibody_pose_prediction"] = w.constants.skip_multibody_prediction ? 0 : 1;
    numbers["collision.separating_axis_culling"] = w.constants.cull_separated_pairs ? 1 : 0;
    numbers["bullet.link_chain_shared"] = w.constants.share_link_chain ? 1 : 0;
    // Pair tests (ellipsoid-ellipsoid, ellipsoid-box) a separating axis
    // answered, and those Bullet's GJK ran, over the trial.
    numbers["collision.pair_tests_culled"] = static_cast<double>(w.culling_stats.culled);
    numbers["collision.pair_tests_run"] = static_cast<double>(w.culling_stats.delegated);
    numbers["collision.self_collision_excluded_pairs"] = static_cast<double>(excluded_pairs_.size());
    numbers["contact.body_stiffness_N_per_m"] = w.constants.body_contact_stiffness_N_per_m;
    numbers["contact.body_damping_N_s_per_m"] = w.constants.body_contact_damping_N_s_per_m;
    numbers["contact.body_friction"] = w.constants.body_contact_friction;
    numbers["contact.standing_overlap_tolerance_m"] = w.constants.standing_overlap_tolerance_m;
    numbers["contact.speculative_reach_factor"] = w.constants.speculative_reach_factor;
    numbers["contact.speculative_reach_slack_m"] = w.constants.speculative_reach_slack_m;
    text["bullet.collision_shape"] =
        "exact ellipsoid (CUSTOM_CONVEX_SHAPE_TYPE) with its pose in the link frame built in, semi-axes shrunk by "
        "the margin";
    text["bullet.multibody"] = w.body.base == BaseType::fixed
                                   ? "Featherstone btMultiBody, fixed base = root, one revolute link per DOF"
                                   : "Featherstone btMultiBody, floating base = root, one revolute link per DOF";
    text["contact.law"] =
        "implicit spring-damper per contact point: F = -k d(t+h) - c v(t+h), one-sided (Bullet soft contact "
        "cfm = 1/(h k + c), erp = h k/(h k + c)); on a surface with law \"cubic\" (F = k d^3 (1 + b dd/dt)) "
        "k and c are set per point and step from the penetration (engine/sim/contact_laws.hpp)";
    text["contact.combination"] =
        "set per pair before the solver: segment-surface uses the surface's friction and restitution; "
        "stiffness and damping are the surface's, each in series with the segment's soft tissue when set; "
        "segment-segment uses each side's tissue (or contact.body_*) in series and contact.body_friction";
    std::string excluded;
    for (const auto& [a, b] : excluded_pairs_) {
        if (!excluded.empty()) excluded += ", ";
        excluded += w.body.segments[a].name + "/" + w.body.segments[b].name;
    }
    text["collision.self_collision_excluded"] = excluded;
}

}  // namespace fallrecon
