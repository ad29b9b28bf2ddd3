#include "sim/fall_constraint_solver.hpp"

#include "sim/implicit_joint_rows.hpp"

namespace fallrecon {

btScalar FallConstraintSolver::solveGroupCacheFriendlySetup(btCollisionObject** bodies, int numBodies,
                                                            btPersistentManifold** manifolds, int numManifolds,
                                                            btTypedConstraint** constraints, int numConstraints,
                                                            const btContactSolverInfo& info, btIDebugDraw* debugDrawer) {
    eliminating_ = built_directly_ = half_responses_ = false;
    stop_rows_.resize(0);
    // M~ at the configuration the rows are built at (the set-up changes no
    // position): convertContacts, called from Bullet's set-up, needs it.
    if (rows_ && body_ && rows_->eliminated()) eliminating_ = factor_effective_mass(info);
    if (!eliminating_) refresh_articulated();  // Bullet sets up every row
    const btScalar result = btMultiBodyConstraintSolver::solveGroupCacheFriendlySetup(
        bodies, numBodies, manifolds, numManifolds, constraints, numConstraints, info, debugDrawer);
    if (!eliminating_) return result;  // nothing to eliminate: Bullet's rows stand as set up
    if (!built_directly_) {
        ++rewritten_steps_;
        // The contact rows only: the joint-limit backstop's rows (off by
        // default, docs/engine.md §3) keep Bullet's M^-1, so with it on the
        // backstop does not see the joints' implicit damping.
        for (btMultiBodyConstraintArray* rows :
             {&m_multiBodyNormalContactConstraints, &m_multiBodyFrictionContactConstraints,
              &m_multiBodyTorsionalFrictionContactConstraints, &m_multiBodySpinningFrictionContactConstraints})
            for (int i = 0; i < rows->size(); ++i) rewrite_row((*rows)[i], info.m_sor);
    }
    if (rows_ && !rows_->stops().empty()) {
        if (built_directly_)
            build_stop_rows(info);
        else
            ++unsolved_stop_steps_;
    }
    // The joint terms' velocity change, before the contacts' iterations (which
    // accumulate their own changes separately and add them at the end).
    body_->applyDeltaVeeMultiDof(shift_.data(), 1.0);
    return result;
}

void FallConstraintSolver::convertContacts(btPersistentManifold** manifolds, int numManifolds,
                                           const btContactSolverInfo& info) {
    if (!eliminating_ || !direct_rows_ || !can_build_rows(manifolds, numManifolds, info)) {
        refresh_articulated();
        btMultiBodyConstraintSolver::convertContacts(manifolds, numManifolds, info);
        return;
    }
    for (int i = 0; i < numManifolds; ++i) build_contact_rows(manifolds[i], info);
    build_non_contact_rows(info);
    built_directly_ = true;
}

void FallConstraintSolver::refresh_articulated() {
    if (!articulated_stale_ || !body_) return;
    // dt = 0: the articulated inertias and transforms at this configuration,
    // no velocity change.
    body_->computeAccelerationsArticulatedBodyAlgorithmMultiDof(0.0, scratch_r_, scratch_v_, scratch_m_, false, false,
                                                                false);
    articulated_stale_ = false;
}

bool FallConstraintSolver::factor_effective_mass(const btContactSolverInfo& info) {
    const double h = info.m_timeStep;
    const MultibodyMassMatrix* mass = rows_->shared_mass();
    if (!mass) {
        own_mass_.update(*body_);
        mass = &own_mass_;
    }
    const int first = mass->first_active();
    const int n = 6 + body_->getNumDofs();
    // M~ = M + h G on the rows' diagonal, factored from M without a copy of it.
    diagonal_gain_.assign(mass->active_size(), 0.0);
    shift_.assign(n, 0.0);
    bool any = false;
    for (int d = 0; d < rows_->dof_count(); ++d) {
        const double gain = rows_->gain(d);
        if (!(gain > 0.0)) continue;
        const int slot = 6 + body_->getLink(rows_->dof_link(d)).m_dofOffset;
        diagonal_gain_[slot - first] += h * gain;
        shift_[slot] = h * gain * (rows_->target_velocity(d) - body_->getVelocityVector()[slot]);
        any = true;
    }
    if (!any && rows_->stops().empty()) return false;
    if (!factor_.compute(mass->active(), mass->active_parents(), diagonal_gain_)) {
        ++unsolved_steps_;  // the trial ends unstable with the reason
        return false;
    }
    factor_.solve(shift_.data() + first);
    return true;
}

void FallConstraintSolver::solve_effective(const btScalar* jac, btScalar* out) {
    const int n = 6 + body_->getNumDofs();
    const int first = n - factor_.size();
    for (int k = 0; k < n; ++k) out[k] = k < first ? 0.0 : jac[k];
    factor_.solve(out + first);
}

void FallConstraintSolver::rewrite_row(btMultiBodySolverConstraint& row, double relaxation) {
    const bool on_a = row.m_multiBodyA == body_, on_b = row.m_multiBodyB == body_;
    if (!on_a && !on_b) return;
    if (!(row.m_jacDiagABInv > 0.0)) return;  // a degenerate row Bullet already disabled
    const int n = 6 + body_->getNumDofs();
    // Bullet's setup: 1/jacDiagABInv = relaxation^-1 (J M^-1 J^T + cfm);
    // rhs = (position error + velocity error) jacDiagABInv; m_cfm = cfm jacDiagABInv.
    const double old_diagonal = relaxation / row.m_jacDiagABInv;
    const double bias = row.m_rhs / row.m_jacDiagABInv;
    double old_denominator = 0.0, new_denominator = 0.0, velocity_shift = 0.0;
    for (const bool side_a : {true, false}) {
        if (side_a ? !on_a : !on_b) continue;
        const int index = side_a ? row.m_jacAindex : row.m_jacBindex;
        const btScalar* jac = &m_data.m_jacobians[index];
        btScalar* delta = &m_data.m_deltaVelocitiesUnitImpulse[index];
        for (int k = 0; k < n; ++k) old_denominator += jac[k] * delta[k];
        work_.resize(n);
        solve_effective(jac, work_.data());
        for (int k = 0; k < n; ++k) {
            delta[k] = work_[k];
            new_denominator += jac[k] * work_[k];
            velocity_shift += jac[k] * shift_[k];
        }
    }
    const double cfm = old_diagonal - old_denominator;
    const double diagonal = new_denominator + cfm;
    if (!(diagonal > SIMD_EPSILON)) {
        row.m_jacDiagABInv = 0;
        row.m_rhs = 0;
        row.m_cfm = 0;
        return;
    }
    row.m_jacDiagABInv = relaxation / diagonal;
    row.m_rhs = (bias - velocity_shift) * row.m_jacDiagABInv;
    row.m_cfm = cfm * row.m_jacDiagABInv;
}

}  // namespace fallrecon
