#pragma once
// Bullet's multibody constraint solver with the joint laws' implicit rows
// eliminated exactly instead of iterated.
//
// Each joint row is a soft bilateral constraint with impulse
// h G (target - qdot_new) (sim/implicit_joint_rows.hpp). Unbounded and
// linear, it can be solved in closed form together with any contact
// impulse J^T lambda:
//
//   M (u - u*) = h G (target - u) + J^T lambda
//   =>  u = u* + M~^-1 h G (target - u*) + M~^-1 J^T lambda,  M~ = M + h G
//
// so the contacts are a PGS solve over the effective mass M~ (the body with
// its joints' implicit damping and stiffness) starting from the velocity the
// joint terms alone give. This is the solution the iterated rows converge
// to, reached without iterating: in the stairwell trial the 26 joint rows
// were 27 of the 28 rows of every PGS iteration, and the iteration cap
// (20) stopped them before convergence in most steps (N vs 2N iterations
// moved final poses by 12.8 cm median over the 3^5 design, docs/engine.md).
//
// Every contact row of the body is for M~: its velocity response
// M~^-1 J^T, its diagonal J M~^-1 J^T plus the row's compliance (cfm), and
// its right-hand side, whose velocity error is taken at the shifted start
// velocity. Restitution keeps Bullet's value from the velocity before the
// shift (no surface here has any).
//
// By default (set_direct_contact_rows) the solver builds those rows itself.
// Otherwise Bullet builds them for M and the solver rewrites them; Bullet's
// set-up computes each row's response with an articulated-body solve that
// the rewrite throws away (15 % of a stairwell trial's instructions). The
// rows built here are Bullet's (sim/fall_contact_rows.cpp: the same normal
// and two friction rows per point, the same compliance, restitution,
// speculative distance and limits); a step with anything they do not cover
// (another moving body, rolling or anisotropic friction, cached friction
// directions, warm-started articulated rows) takes Bullet's set-up and the
// rewrite. The rows built here hold only the first half of their response,
// L^-T J^T with M~ = L^T L, which is all the contacts' row-space iterations
// need (sim/fall_row_space_iterations.cpp); it is completed to M~^-1 J^T
// only when Bullet's iterations run instead.

#include <vector>

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>

#include "sim/contact_jacobian.hpp"
#include "sim/multibody_mass_matrix.hpp"
#include "sim/spd_factor.hpp"

namespace fallrecon {

class ImplicitJointRows;

class FallConstraintSolver final : public btMultiBodyConstraintSolver {
public:
    // The rows to eliminate and their body; null: Bullet's solver unchanged.
    void eliminate(ImplicitJointRows* rows, btMultiBody* body) {
        rows_ = rows;
        body_ = body;
    }

    // The body's velocity step was not Bullet's (BulletWorld::
    // set_velocity_step), so Bullet's articulated-body caches are from an
    // earlier configuration; refresh_articulated() brings them up to date
    // (a zero-length pass) if so, and every path here that hands the body to
    // Bullet's row set-up calls it first.
    void mark_articulated_stale() { articulated_stale_ = true; }
    void refresh_articulated();

    // Contact rows built for M~ directly (true) or built by Bullet and rewritten.
    void set_direct_contact_rows(bool direct) { direct_rows_ = direct; }
    bool direct_contact_rows() const { return direct_rows_; }

    // Steps whose effective mass M + h G could not be factored (its joint
    // rows then went unsolved); 0 for any valid body.
    int unsolved_steps() const { return unsolved_steps_; }
    // (Sub)steps with joint terms eliminated whose contact rows Bullet built
    // and this solver rewrote (direct rows off, or a case they do not cover).
    int rewritten_steps() const { return rewritten_steps_; }

    // The contacts' iterations carried in row space (on by default; sim/
    // fall_row_space_iterations.cpp) when every row is a contact row of the
    // body built here; otherwise Bullet's. Steps that used them.
    void set_row_space_iterations(bool on) { row_space_ = on; }
    // The share of the step over which positions advance with the solved
    // velocity (1/2 for midpoint steps): the contacts' and stops' implicit
    // springs and speculative gaps see that much of the step.
    void set_position_fraction(double f) { position_fraction_ = f; }
    int row_space_steps() const { return row_space_steps_; }
    // (Sub)steps whose hard-stop rows (ImplicitJointRows::stops) could not
    // be solved because the row-space iterations did not apply; 0 in every
    // bundled case.
    int unsolved_stop_steps() const { return unsolved_stop_steps_; }
    // Hard-stop rows built, summed over the (sub)steps.
    long stop_rows_built() const { return stop_rows_built_; }

protected:
    btScalar solveGroupCacheFriendlySetup(btCollisionObject** bodies, int numBodies, btPersistentManifold** manifolds,
                                          int numManifolds, btTypedConstraint** constraints, int numConstraints,
                                          const btContactSolverInfo& info, btIDebugDraw* debugDrawer) override;

    void convertContacts(btPersistentManifold** manifolds, int numManifolds, const btContactSolverInfo& info) override;

    btScalar solveGroupCacheFriendlyIterations(btCollisionObject** bodies, int numBodies,
                                               btPersistentManifold** manifolds, int numManifolds,
                                               btTypedConstraint** constraints, int numConstraints,
                                               const btContactSolverInfo& info, btIDebugDraw* debugDrawer) override;

private:
    // M~ and its factor, and the joint terms' velocity change (not yet
    // applied). False if there is nothing to eliminate or M~ is not
    // positive definite (counted in unsolved_steps).
    bool factor_effective_mass(const btContactSolverInfo& info);
    void rewrite_row(btMultiBodySolverConstraint& row, double relaxation);

    // sim/fall_contact_rows.cpp
    bool can_build_rows(btPersistentManifold** manifolds, int count, const btContactSolverInfo& info) const;
    void build_contact_rows(btPersistentManifold* manifold, const btContactSolverInfo& info);
    // One side (A, B) of a row: its Jacobian and (half) response, their
    // slot in the solver's data and the body's velocity slot (a static side
    // has none).
    struct RowSide {
        btScalar* jacobian = nullptr;
        btScalar* response = nullptr;
        int jacobian_index = -1, velocity_index = -1;
    };
    void build_row(btMultiBodySolverConstraint& row, const btVector3& normal, btManifoldPoint& point,
                   const btContactSolverInfo& info, bool friction, const RowSide* sides);
    void build_non_contact_rows(const btContactSolverInfo& info);
    // sim/fall_stop_rows.cpp: the hard stops' one-sided rows, after the
    // contacts' and in their own storage (Bullet knows nothing of them).
    void build_stop_rows(const btContactSolverInfo& info);
    int contact_row_count() const;

    // sim/fall_row_space_iterations.cpp. Rows are numbered normal rows
    // first, then friction rows, then the hard stops' rows.
    bool row_space_applies(const btContactSolverInfo& info) const;
    btMultiBodySolverConstraint& row(int r);
    void build_row_coupling();
    // The rows' responses M~^-1 J^T from their first halves, for Bullet's
    // iterations.
    void complete_responses();
    void apply_row_impulse(int r, double delta);
    double resolve_row(int r);
    double resolve_friction_pair(int a, int b);
    // M~^-1 J^T for the body's Jacobian jac (length 6 + DOFs).
    void solve_effective(const btScalar* jac, btScalar* out);

    ImplicitJointRows* rows_ = nullptr;
    btMultiBody* body_ = nullptr;
    MultibodyMassMatrix own_mass_;
    std::vector<double> diagonal_gain_;  // h G on M's diagonal (M~ = M + diag)
    SpdFactor factor_;
    std::vector<double> shift_, work_;
    bool direct_rows_ = true;
    bool row_space_ = true;
    double position_fraction_ = 1.0;
    int row_space_steps_ = 0;
    // Row space: each row's half response y = L^-T J^T summed over its sides
    // and its non-zero entries (from half_begin_[r]), the coupling
    // W = J M~^-1 J^T = Y^T Y, c = J dv, and the final dv.
    struct HalfEntry {
        int index;
        double value;
    };
    std::vector<HalfEntry> half_entries_;
    std::vector<int> half_begin_;
    std::vector<double> row_half_, coupling_, row_velocity_, velocity_change_;
    bool articulated_stale_ = false;
    ContactJacobianScratch jacobian_scratch_;
    btAlignedObjectArray<btScalar> scratch_r_;
    btAlignedObjectArray<btVector3> scratch_v_;
    btAlignedObjectArray<btMatrix3x3> scratch_m_;
    // This setup's state: M~ factored with joint terms to eliminate, and
    // whether the contact rows were built directly.
    bool eliminating_ = false, built_directly_ = false;
    // The direct rows' responses hold only their first half, L^-T J^T
    // (sim/fall_contact_rows.cpp), until complete_responses().
    bool half_responses_ = false;
    int unsolved_steps_ = 0, rewritten_steps_ = 0, unsolved_stop_steps_ = 0;
    long stop_rows_built_ = 0;
    btAlignedObjectArray<btMultiBodySolverConstraint> stop_rows_;
    std::vector<double> stop_half_;  // each stop row's L^-T J^T, n per row
};

}  // namespace fallrecon
