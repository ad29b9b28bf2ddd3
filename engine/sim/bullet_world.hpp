#pragma once
// One Bullet world holding one body (a Featherstone btMultiBody built from a
// MultibodyLayout) and the static scene. Owns every Bullet object it makes;
// nothing global is touched, so worlds in different threads are independent.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include "fallrecon/body_model.hpp"
#include "fallrecon/case.hpp"
#include "sim/contact_laws.hpp"
#include "sim/multibody_layout.hpp"

namespace fallrecon {

class ImplicitJointRows;
class LinkChain;

// Engine constants that are not case settings, recorded with every result.
struct EngineConstants {
    double collision_margin_m = 0.01;        // ellipsoids: semi-axes shrunk by it
    double box_margin_m = 0.005;
    double max_coordinate_velocity_rad_s = 1e3;
    double max_applied_impulse_N_s = 1e9;
    // Segment-segment contacts: each side's compliance when the segment has
    // no soft tissue of its own (combined in series).
    double body_contact_stiffness_N_per_m = 2.0e5;
    double body_contact_damping_N_s_per_m = 2.0e3;
    double body_contact_friction = 0.5;
    double erp = 0.2;
    double erp2 = 0.2;
    double global_cfm = 0.0;
    double restitution_velocity_threshold_m_s = 0.2;
    // btMultiBodyJointLimitConstraint at each DOF's range, on top of the
    // implicit stop: off, it double-counts the stop and injects energy
    // (measured, docs/engine.md).
    bool joint_limit_backstop = false;
    // The backstop sits this far beyond each limit, plus the stop's ramp.
    double backstop_beyond_ramp_rad = 0.0;
    // Pairs of segments that already overlap in the standing reference pose
    // by more than this are excluded from self-collision (they would be
    // pushed apart at t = 0).
    double standing_overlap_tolerance_m = 0.005;
    // Bullet's RK4 option for the multibody's unconstrained dynamics.
    bool use_rk4 = false;
    // Speculative contacts (BulletWorld::set_segment_motion): a positive-gap
    // point is solved only if the pair could close the gap within the step
    // at this many times its start-of-step relative speed, plus the slack
    // (factor 0: every point is solved).
    double speculative_reach_factor = 2.0;
    double speculative_reach_slack_m = 1e-4;
    // Bullet's early exit of the PGS iterations: stop once the largest
    // squared row residual of an iteration (a velocity correction, (m/s)^2)
    // is at most this, i.e. every row is converged to 1e-5 m/s (0: always
    // run every iteration). Stairwell: 35 % of the solver's iterations run.
    double solver_residual_threshold = 1e-10;
    // The implicit part of the joint laws (damping, stiffness x step) as
    // solver rows coupled with the contacts (sim/implicit_joint_rows.hpp)
    // instead of the per-DOF formula with the free-floating inverse inertia.
    bool implicit_joint_rows = true;
    // ... solved exactly, folded into the mass matrix the contacts see
    // (sim/fall_constraint_solver.hpp), instead of iterated as PGS rows.
    bool eliminate_joint_rows = true;
    // ... with the body's contact rows built for that mass directly instead
    // of built by Bullet for M and rewritten (the same rows, without
    // Bullet's articulated solve per row; sim/fall_contact_rows.cpp).
    bool direct_contact_rows = true;
    // With the direct rows: the contacts' PGS iterations carried in row
    // space (each row's velocity along every row, updated through
    // W = J M~^-1 J^T) instead of over the body's coordinates
    // (sim/fall_row_space_iterations.cpp).
    bool row_space_iterations = true;
    // Bullet's GJK skipped for ellipsoid-ellipsoid and ellipsoid-box pairs
    // a separating axis proves farther apart than any contact Bullet keeps
    // (sim/separated_pair_culling.hpp); bit-identical results, less work.
    bool cull_separated_pairs = true;
    // Bullet's prediction of the multibody's end-of-step pose, which feeds
    // only continuous collision detection (off) and debug drawing, skipped.
    bool skip_multibody_prediction = true;
    // The unconstrained velocity step from the mass matrix the trial builds
    // every step and a Newton-Euler bias (sim/multibody_bias_forces.hpp)
    // instead of Bullet's articulated-body algorithm (where the trial's
    // configuration allows it: simulate.cpp).
    bool engine_velocity_step = true;
    // The links' world poses walked once per step and shared by the
    // colliders, the links' cached transforms and the trial's state
    // (sim/link_chain.hpp) instead of walked by each; bit-identical.
    bool share_link_chain = true;
    DummyLinkProperties dummy;
};

// Identifies a collision object: a segment or a surface.
struct ColliderTag {
    bool is_segment = false;
    int index = -1;
};
ColliderTag collider_tag(const btCollisionObject* object);

// A segment's rigid motion (world): COM, its velocity, angular velocity.
struct SegmentMotion {
    Vec3 com = Vec3::Zero();
    Vec3 velocity = Vec3::Zero();
    Vec3 angular_velocity = Vec3::Zero();
};

// Effective contact law of one pair (what the solver actually uses).
struct PairMaterial {
    double friction = 0.0;
    double restitution = 0.0;
    double stiffness_N_per_m = 0.0;
    double damping_N_s_per_m = 0.0;
    // A cubic-law surface (engine/sim/contact_laws.hpp): K and C are set per
    // point from the penetration; stiffness/damping above then hold only the
    // segment's soft tissue (0 without), put in series with them.
    bool cubic = false;
    CubicContactLaw cubic_law;
};

class BulletWorld {
public:
    BulletWorld(const BodyModel& body, const MultibodyLayout& layout, const Scene& scene,
                const SimulationSettings& settings, const EngineConstants& constants = {});
    ~BulletWorld();
    BulletWorld(const BulletWorld&) = delete;
    BulletWorld& operator=(const BulletWorld&) = delete;

    btMultiBody& multibody() { return *multibody_; }
    const btMultiBody& multibody() const { return *multibody_; }
    btMultiBodyDynamicsWorld& world();
    // Null when EngineConstants::implicit_joint_rows is off.
    ImplicitJointRows* joint_rows();
    // Steps whose joint rows the eliminating solver could not solve (M + h G
    // not positive definite; 0 for any valid body): the trial flags them.
    int joint_rows_unsolved() const;
    // Steps whose hard-stop rows (SimulationSettings::stop_rows) were left
    // unsolved: the trial flags them.
    int stop_rows_unsolved() const;

    // One step of exactly h: the caller has added this step's forces.
    void step(double h);

    // The body's unconstrained velocity step u += h M^-1 (Q - C), taken by
    // the caller (it has M factored) instead of Bullet's articulated-body
    // algorithm; the step returns false to leave that step to Bullet. While
    // set, Bullet's articulated-body caches (which only its own row set-up
    // and calcAccelerationDeltasMultiDof read) are brought up to date by a
    // zero-length pass whenever something of Bullet's needs them: the
    // solver's fallback rows, refresh_articulated_caches(). Null: Bullet's.
    void set_velocity_step(std::function<bool(double)> step);
    void refresh_articulated_caches();

    const std::vector<std::pair<int, int>>& excluded_segment_pairs() const { return excluded_pairs_; }
    PairMaterial material(ColliderTag a, ColliderTag b) const;

    void record_settings(std::map<std::string, double>& numbers, std::map<std::string, std::string>& text) const;

    int link_count() const { return multibody_->getNumLinks(); }

    // Speculative contact points (positive gap) that a pair cannot close
    // within the step are left out of the solve: a manifold's points are
    // solved when their gap is at most speculative_reach_factor * h * the
    // largest relative speed of its points at the start of the step, plus
    // speculative_reach_slack_m. The caller gives each segment's motion
    // before the step; none given: every point is solved (Bullet's default).
    void set_segment_motion(const std::vector<SegmentMotion>& motion);
    double reachable_gap(const btPersistentManifold& manifold, ColliderTag a, ColliderTag b, double h) const;
    // EngineConstants::skip_multibody_prediction.
    bool skips_multibody_prediction() const;
    // EngineConstants::share_link_chain, and the chain walked at the end of
    // the last step (null when not shared or before the first step; check
    // LinkChain::current before reading it).
    bool shares_link_chain() const;
    // Midpoint steps: the positions advance half a step with the velocity
    // at its start (drift) before the step's forces, contacts and solve,
    // and the other half with the solved velocity.
    void set_midpoint(bool on);
    void drift(double dt);
    bool single_point_contacts() const;
    const LinkChain* link_chain() const;
    // The penetration rate (> 0 closing) of a contact point at the start of
    // the step, from the segments' motion (0 when none was given).
    double penetration_rate(const btManifoldPoint& point, ColliderTag a, ColliderTag b) const;

private:
    Vec3 velocity_at(ColliderTag t, const btVector3& p) const;
    struct Impl;
    std::unique_ptr<Impl> impl_;
    btMultiBody* multibody_ = nullptr;
    std::vector<std::pair<int, int>> excluded_pairs_;
    std::vector<SegmentMotion> segment_motion_;
};

}  // namespace fallrecon
