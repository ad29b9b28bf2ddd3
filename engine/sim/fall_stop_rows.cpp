// The hard stops as one-sided rows of the contacts' solve
// (SimulationSettings::stop_rows; ImplicitJointRows::StopRow).
//
// The per-DOF formula stops a DOF with the torque its free-floating inverse
// inertia (M^-1)_ii says is enough. When the distal segment is held by a
// contact that mobility is far too large, so the stop yields by an amount
// that depends on the step (for the exponential stop the torque it can hold
// at rest tends to 1 / (h^2 m lambda), whatever the penetration).
// A row of the contacts' solve sees the mobility the body actually has,
// contacts included, through M~ = M + h G and the coupling with the contact
// rows (sim/fall_row_space_iterations.cpp).
//
// Each row is built like a compliant contact's normal row: Jacobian
// sign * e_slot on the DOF's coordinate, impulse >= 0 (the stop only pushes
// the DOF back into its range), and the stop's spring linearised as the
// trial gives it (the law's tangent at the predicted end-of-step
// penetration, taken at the current one), F(t+h) = g + h k v_in(t+h), which
// in Bullet's row form is cfm = 1 / (h^2 k) and a positional term g / (h k)
// (for a linear stop, g = k d: Bullet's contact erp / h times the
// penetration d). g < 0, a DOF short of where that tangent pushes, makes
// the row speculative: it acts only if the DOF would get there.
//
// A rigid stop (SimulationSettings::rigid_stops) is the same row without
// compliance: the rate into the stop after the step is at most the
// distance left to the limit over h (speculative, so the DOF ends the step
// on the limit with its rate into it gone: an inelastic stop, at any step),
// and a DOF found past the limit is led back at penetration / relaxation.

#include <algorithm>

#include "sim/fall_constraint_solver.hpp"
#include "sim/implicit_joint_rows.hpp"

namespace fallrecon {

void FallConstraintSolver::build_stop_rows(const btContactSolverInfo& info) {
    const double h = info.m_timeStep;
    const int n = 6 + body_->getNumDofs();
    const int first = n - factor_.size();
    const btScalar* velocity = body_->getVelocityVector();
    const std::vector<ImplicitJointRows::StopRow>& stops = rows_->stops();
    stop_half_.assign(stops.size() * static_cast<std::size_t>(n), 0.0);
    stop_rows_built_ += static_cast<long>(stops.size());
    for (std::size_t i = 0; i < stops.size(); ++i) {
        const ImplicitJointRows::StopRow& stop = stops[i];
        const int slot = 6 + body_->getLink(rows_->dof_link(stop.dof)).m_dofOffset;
        double* half = &stop_half_[i * static_cast<std::size_t>(n)];
        half[slot] = stop.sign;
        factor_.half_solve_path(half + first, slot - first);
        double diagonal = 0.0;
        for (int k = first; k < n; ++k) diagonal += half[k] * half[k];
        const bool rigid = stop.rigid_relaxation_s > 0.0;
        const double stiffness = std::max(stop.stiffness_Nm_per_rad, 1e-9);
        const double cfm = rigid ? 0.0 : 1.0 / (position_fraction_ * h * h * stiffness);
        diagonal += cfm;
        btMultiBodySolverConstraint& row = stop_rows_.expandNonInitializing();
        row = btMultiBodySolverConstraint();
        row.m_jacDiagABInv = diagonal > SIMD_EPSILON ? info.m_sor / diagonal : 0.0;
        // The rate out of the stop after the joint terms' shift.
        const double outward = stop.sign * (velocity[slot] + shift_[slot]);
        const double velocity_error = -outward;
        double positional_error = stop.torque_Nm / (position_fraction_ * h * stiffness);
        if (rigid)
            positional_error = stop.penetration_rad < 0.0 ? stop.penetration_rad / (position_fraction_ * h)
                                                          : stop.penetration_rad / std::max(stop.rigid_relaxation_s, h);
        row.m_rhs = (positional_error + velocity_error) * row.m_jacDiagABInv;
        row.m_cfm = cfm * row.m_jacDiagABInv;
        row.m_lowerLimit = 0.0;
        row.m_upperLimit = 1e10;
        row.m_appliedImpulse = 0.0;
        row.m_appliedPushImpulse = 0.0;
        row.m_orgDofIndex = stop.dof;
    }
}

}  // namespace fallrecon
