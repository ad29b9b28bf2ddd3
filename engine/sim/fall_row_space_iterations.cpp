// The contacts' projected Gauss-Seidel iterations in row space
// (FallConstraintSolver::set_row_space_iterations; docs/engine.md §3, "The
// contacts iterated in row space").
//
// Bullet's iteration resolves a row by reading the body's accumulated
// velocity change along the row's Jacobian (a dot product over all the
// body's coordinates) and, once the impulse is clamped, adding the row's
// response times the impulse change to that velocity change, twice (the
// solver's copy and the body's). With every row on the one body, the
// velocity change only ever enters through the rows' Jacobians, so the same
// iteration can carry, instead of the velocity change, its projection on
// every row, c = J dv, and update it with the rows' coupling
// W = J M~^-1 J^T: a row costs the number of rows instead of three or four
// passes over the coordinates. The order of the rows, the clamps (the
// normal impulse non-negative, the friction pair inside its cone as Bullet's
// resolveConeFrictionConstraintRows clips it), the residual and
// the early exit are Bullet's; the velocity change is applied to the body
// once, after the last iteration. The same iteration, not the same
// rounding. W comes from the rows' half responses y = L^-T J^T
// (sim/fall_contact_rows.cpp) as Y^T Y, and the velocity change as
// L^-1 (Y lambda): no row needs its full response M~^-1 J^T unless Bullet's
// iterations run instead (complete_responses).

#include <algorithm>
#include <cmath>

#include "sim/fall_constraint_solver.hpp"

namespace fallrecon {

bool FallConstraintSolver::row_space_applies(const btContactSolverInfo& info) const {
    if (!row_space_ || !eliminating_ || !built_directly_) return false;
    const bool cone = (info.m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS) &&
                      !(info.m_solverMode & SOLVER_DISABLE_IMPLICIT_CONE_FRICTION);
    if (!cone || info.m_splitImpulse) return false;
    // Only the body's contact rows: nothing of Bullet's rigid-body rows, no
    // joint-limit rows, no rolling or spinning friction.
    if (m_tmpSolverContactConstraintPool.size() || m_tmpSolverNonContactConstraintPool.size() ||
        m_tmpSolverContactFrictionConstraintPool.size() || m_tmpSolverContactRollingFrictionConstraintPool.size() ||
        m_multiBodyNonContactConstraints.size() || m_multiBodyTorsionalFrictionContactConstraints.size() ||
        m_multiBodySpinningFrictionContactConstraints.size())
        return false;
    return m_multiBodyFrictionContactConstraints.size() == 2 * m_multiBodyNormalContactConstraints.size();
}

int FallConstraintSolver::contact_row_count() const {
    return m_multiBodyNormalContactConstraints.size() + m_multiBodyFrictionContactConstraints.size();
}

btMultiBodySolverConstraint& FallConstraintSolver::row(int r) {
    const int normals = m_multiBodyNormalContactConstraints.size();
    if (r < normals) return m_multiBodyNormalContactConstraints[r];
    const int contacts = contact_row_count();
    return r < contacts ? m_multiBodyFrictionContactConstraints[r - normals] : stop_rows_[r - contacts];
}

void FallConstraintSolver::build_row_coupling() {
    const int n = 6 + body_->getNumDofs();
    const int contacts = contact_row_count();
    const int rows = contacts + stop_rows_.size();
    // Each row's half response y = L^-T J^T summed over its sides (both on
    // the body for a contact between two of its segments), and its non-zero
    // entries: y is zero off the paths from the root to the segments
    // touched.
    row_half_.resize(static_cast<std::size_t>(rows) * n);
    half_entries_.clear();
    half_begin_.assign(1, 0);
    for (int r = 0; r < rows; ++r) {
        double* half = &row_half_[static_cast<std::size_t>(r) * n];
        if (r >= contacts) {
            const double* stop = &stop_half_[static_cast<std::size_t>(r - contacts) * n];
            std::copy(stop, stop + n, half);
            for (int k = 0; k < n; ++k)
                if (half[k] != 0.0) half_entries_.push_back({k, half[k]});
            half_begin_.push_back(static_cast<int>(half_entries_.size()));
            continue;
        }
        const btMultiBodySolverConstraint& c = row(r);
        const bool on_a = c.m_multiBodyA == body_, on_b = c.m_multiBodyB == body_;
        const btScalar* first = &m_data.m_deltaVelocitiesUnitImpulse[on_a ? c.m_jacAindex : c.m_jacBindex];
        if (on_a && on_b) {
            const btScalar* second = &m_data.m_deltaVelocitiesUnitImpulse[c.m_jacBindex];
            for (int k = 0; k < n; ++k) half[k] = first[k] + second[k];
        } else {
            std::copy(first, first + n, half);
        }
        for (int k = 0; k < n; ++k)
            if (half[k] != 0.0) half_entries_.push_back({k, half[k]});
        half_begin_.push_back(static_cast<int>(half_entries_.size()));
    }
    // W = J M~^-1 J^T = Y^T Y, symmetric: each pair once.
    coupling_.resize(static_cast<std::size_t>(rows) * rows);
    for (int r = 0; r < rows; ++r) {
        const HalfEntry* begin = half_entries_.data() + half_begin_[r];
        const HalfEntry* end = half_entries_.data() + half_begin_[r + 1];
        for (int s = r; s < rows; ++s) {
            const double* half = &row_half_[static_cast<std::size_t>(s) * n];
            double w = 0.0;
            for (const HalfEntry* e = begin; e != end; ++e) w += e->value * half[e->index];
            coupling_[static_cast<std::size_t>(r) * rows + s] = w;
            coupling_[static_cast<std::size_t>(s) * rows + r] = w;
        }
    }
    row_velocity_.assign(rows, 0.0);
}

void FallConstraintSolver::complete_responses() {
    if (!half_responses_) return;
    const int n = 6 + body_->getNumDofs();
    const int first = n - factor_.size();
    for (btMultiBodyConstraintArray* rows : {&m_multiBodyNormalContactConstraints, &m_multiBodyFrictionContactConstraints})
        for (int i = 0; i < rows->size(); ++i) {
            const btMultiBodySolverConstraint& c = (*rows)[i];
            if (c.m_multiBodyA == body_) factor_.complete_solve(&m_data.m_deltaVelocitiesUnitImpulse[c.m_jacAindex] + first);
            if (c.m_multiBodyB == body_) factor_.complete_solve(&m_data.m_deltaVelocitiesUnitImpulse[c.m_jacBindex] + first);
        }
    half_responses_ = false;
}

void FallConstraintSolver::apply_row_impulse(int r, double delta) {
    const int rows = static_cast<int>(row_velocity_.size());
    const double* w = &coupling_[static_cast<std::size_t>(r) * rows];
    for (int s = 0; s < rows; ++s) row_velocity_[s] += w[s] * delta;
}

double FallConstraintSolver::resolve_row(int r) {
    btMultiBodySolverConstraint& c = row(r);
    double delta = c.m_rhs - c.m_appliedImpulse * c.m_cfm;
    delta -= row_velocity_[r] * c.m_jacDiagABInv;
    const double sum = c.m_appliedImpulse + delta;
    if (sum < c.m_lowerLimit) {
        delta = c.m_lowerLimit - c.m_appliedImpulse;
        c.m_appliedImpulse = c.m_lowerLimit;
    } else if (sum > c.m_upperLimit) {
        delta = c.m_upperLimit - c.m_appliedImpulse;
        c.m_appliedImpulse = c.m_upperLimit;
    } else {
        c.m_appliedImpulse = sum;
    }
    apply_row_impulse(r, delta);
    return delta / c.m_jacDiagABInv;
}

double FallConstraintSolver::resolve_friction_pair(int a, int b) {
    btMultiBodySolverConstraint& ca = row(a);
    btMultiBodySolverConstraint& cb = row(b);
    // Both from the velocity change before either is applied, B first, as
    // Bullet computes them.
    double delta_b = cb.m_rhs - cb.m_appliedImpulse * cb.m_cfm - row_velocity_[b] * cb.m_jacDiagABInv;
    const double sum_b = cb.m_appliedImpulse + delta_b;
    double delta_a = ca.m_rhs - ca.m_appliedImpulse * ca.m_cfm - row_velocity_[a] * ca.m_jacDiagABInv;
    const double sum_a = ca.m_appliedImpulse + delta_a;
    if (sum_a * sum_a + sum_b * sum_b >= ca.m_lowerLimit * cb.m_lowerLimit) {
        // Bullet scales the limits by sin and cos of atan2(sum_a, sum_b): the
        // same ratios without the angle (atan2(0, 0) = 0: sin 0, cos 1).
        const double length = std::sqrt(sum_a * sum_a + sum_b * sum_b);
        const double sine = length > 0.0 ? sum_a / length : 0.0;
        const double cosine = length > 0.0 ? sum_b / length : 1.0;
        const double clip_a = std::fabs(ca.m_lowerLimit * sine);
        const double clip_b = std::fabs(cb.m_lowerLimit * cosine);
        auto clamp = [](btMultiBodySolverConstraint& c, double sum, double clip, double& delta) {
            if (sum < -clip) {
                delta = -clip - c.m_appliedImpulse;
                c.m_appliedImpulse = -clip;
            } else if (sum > clip) {
                delta = clip - c.m_appliedImpulse;
                c.m_appliedImpulse = clip;
            } else {
                c.m_appliedImpulse = sum;
            }
        };
        clamp(ca, sum_a, clip_a, delta_a);
        clamp(cb, sum_b, clip_b, delta_b);
    } else {
        ca.m_appliedImpulse = sum_a;
        cb.m_appliedImpulse = sum_b;
    }
    apply_row_impulse(a, delta_a);
    apply_row_impulse(b, delta_b);
    return delta_a / ca.m_jacDiagABInv + delta_b / cb.m_jacDiagABInv;
}

btScalar FallConstraintSolver::solveGroupCacheFriendlyIterations(btCollisionObject** bodies, int numBodies,
                                                                 btPersistentManifold** manifolds, int numManifolds,
                                                                 btTypedConstraint** constraints, int numConstraints,
                                                                 const btContactSolverInfo& info,
                                                                 btIDebugDraw* debugDrawer) {
    if (!row_space_applies(info)) {
        if (stop_rows_.size()) ++unsolved_stop_steps_;
        complete_responses();
        return btMultiBodyConstraintSolver::solveGroupCacheFriendlyIterations(
            bodies, numBodies, manifolds, numManifolds, constraints, numConstraints, info, debugDrawer);
    }
    ++row_space_steps_;
    build_row_coupling();
    const int normals = m_multiBodyNormalContactConstraints.size();
    const int frictions = m_multiBodyFrictionContactConstraints.size();
    const int most = std::max(m_maxOverrideNumSolverIterations, info.m_numIterations);
    for (int iteration = 0; iteration < most; ++iteration) {
        double residual = 0.0;  // squared, the largest over the rows (btMax keeps a NaN from a disabled row)
        auto keep = [&](double r) { residual = residual > r * r ? residual : r * r; };
        if (iteration < info.m_numIterations) {
            // The stops first, as Bullet takes its non-contact rows first.
            for (int s = 0; s < stop_rows_.size(); ++s) keep(resolve_row(normals + frictions + s));
            for (int r = 0; r < normals; ++r) keep(resolve_row(r));
            for (int f = 0; f + 1 < frictions; f += 2) {
                btMultiBodySolverConstraint& fa = m_multiBodyFrictionContactConstraints[f];
                btMultiBodySolverConstraint& fb = m_multiBodyFrictionContactConstraints[f + 1];
                if (fa.m_frictionIndex != fb.m_frictionIndex) continue;
                const double total = m_multiBodyNormalContactConstraints[fa.m_frictionIndex].m_appliedImpulse;
                fa.m_lowerLimit = -(fa.m_friction * total);
                fa.m_upperLimit = fa.m_friction * total;
                fb.m_lowerLimit = -(fb.m_friction * total);
                fb.m_upperLimit = fb.m_friction * total;
                keep(resolve_friction_pair(normals + f, normals + f + 1));
            }
        } else {
            for (int r = 0; r < normals; ++r) keep(0.0);
        }
        m_leastSquaresResidual = residual;
        if (residual <= info.m_leastSquaresResidualThreshold || iteration >= most - 1) {
            m_analyticsData.m_numSolverCalls++;
            m_analyticsData.m_numIterationsUsed = iteration + 1;
            m_analyticsData.m_islandId = numBodies > 0 ? bodies[0]->getCompanionId() : -2;
            m_analyticsData.m_numBodies = numBodies;
            m_analyticsData.m_numContactManifolds = numManifolds;
            m_analyticsData.m_remainingLeastSquaresResidual = residual;
            break;
        }
    }
    // The velocity change the impulses make, once: M~^-1 J^T lambda =
    // L^-1 (Y lambda), into the body's pending change (Bullet's world adds
    // it to the velocity after the solve) and the solver's copy of it.
    const int n = 6 + body_->getNumDofs();
    const int rows = normals + frictions + stop_rows_.size();
    velocity_change_.assign(n, 0.0);
    for (int r = 0; r < rows; ++r) {
        const double impulse = row(r).m_appliedImpulse;
        for (int e = half_begin_[r]; e < half_begin_[r + 1]; ++e)
            velocity_change_[half_entries_[e].index] += half_entries_[e].value * impulse;
    }
    factor_.complete_solve(velocity_change_.data() + (n - factor_.size()));
    body_->applyDeltaVeeMultiDof2(velocity_change_.data(), 1.0);
    const int slot = body_->getCompanionId();
    if (slot >= 0 && slot + n <= m_data.m_deltaVelocities.size())
        for (int k = 0; k < n; ++k) m_data.m_deltaVelocities[slot + k] = velocity_change_[k];
    body_->setPosUpdated(false);
    return 0.0;
}

}  // namespace fallrecon
