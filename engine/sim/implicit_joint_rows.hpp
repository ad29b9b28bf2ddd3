#pragma once
// The implicit part of the passive joint laws as rows of Bullet's constraint
// solve, one per DOF: each row applies the torque -G (qdot_new - target)
// with G = c + theta h k (damping plus the law's stiffness times the step),
// solved together with the contacts.
//
// Why rows and not a per-DOF formula: the semi-implicit torque
// (tau - c qdot) / (1 + h m G) needs the DOF's inverse inertia m, and the
// free-floating m is far too large for a DOF whose distal segment is held by
// a contact (an ankle in stance: m 157 against the few rad/(N m s^2) of the
// body pivoting on the foot). The per-DOF formula then weakens the damping
// and the stops by a factor 1 + h m G that depends on the step, which made
// the standing collapse, and everything after it, step-dependent
// (docs/engine.md, "Convergence"). As a soft bilateral constraint row with
// CFM 1/(h G) the solver uses the actual mobility, contacts included.

#include <vector>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>

namespace fallrecon {

class MultibodyMassMatrix;

class ImplicitJointRows final : public btMultiBodyConstraint {
public:
    // dof_links[d]: the Bullet link of DOF d (one revolute link per DOF).
    ImplicitJointRows(btMultiBody* body, const std::vector<int>& dof_links);

    // This step's gain G (N m s/rad; <= 0 leaves the row out) and target
    // velocity (rad/s).
    void set_row(int dof, double gain, double target_velocity);
    double gain(int dof) const { return gain_[dof]; }
    double target_velocity(int dof) const { return target_velocity_[dof]; }
    int dof_count() const { return static_cast<int>(dof_links_.size()); }
    int dof_link(int dof) const { return dof_links_[dof]; }

    // Eliminated (the default, EngineConstants::eliminate_joint_rows): the
    // rows are not handed to Bullet's iterative solve; the world's
    // constraint solver folds them exactly into the mass matrix the contacts
    // see (sim/fall_constraint_solver.hpp). Otherwise each is a soft row of
    // the PGS solve.
    void set_eliminated(bool eliminated) { eliminated_ = eliminated; }
    bool eliminated() const { return eliminated_; }
    // M at this step's configuration, if the trial has built it (the
    // eliminating solver builds its own otherwise).
    void share_mass(const MultibodyMassMatrix* mass) { mass_ = mass; }
    const MultibodyMassMatrix* shared_mass() const { return mass_; }
    // The row's torque in the last solve (N m): impulse / h.
    double last_torque(int dof, double h) { return getAppliedImpulse(dof) / h; }
    int rows_solved() const { return rows_solved_; }

    // A hard stop as a one-sided row of the contacts' solve
    // (SimulationSettings::stop_rows): the row may only push the DOF back
    // into its range, with the stop law's spring linearised like a
    // compliant contact, F = g + (h k) v_in(t+h) >= 0 (g the stop's torque
    // beyond the curve, k its slope, both of the law's tangent at the end of
    // step penetration the trial predicts; v_in the rate into the stop).
    // g < 0: the DOF is short of where that tangent pushes, and the row acts
    // only if it would get there (a speculative contact). Solved with the
    // actual mobility, contacts included, which the per-DOF formula's
    // free-floating (M^-1)_ii is not.
    struct StopRow {
        int dof = 0;
        double sign = 1.0;  // +1: lower limit (pushes q up), -1: upper
        double torque_Nm = 0.0;
        double stiffness_Nm_per_rad = 0.0;
        // SimulationSettings::rigid_stops: > 0 makes the row a rigid limit
        // (no compliance) that leads a DOF found past it back at
        // penetration / this time; short of the limit it is speculative (it
        // lets the DOF reach the limit within the step, no further).
        double rigid_relaxation_s = 0.0;
        double penetration_rad = 0.0;  // past the limit: > 0
    };
    void clear_stops() { stops_.clear(); }
    void add_stop(const StopRow& stop) { stops_.push_back(stop); }
    const std::vector<StopRow>& stops() const { return stops_; }

    void finalizeMultiDof() override;
    int getIslandIdA() const override;
    int getIslandIdB() const override { return getIslandIdA(); }
    void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                              const btContactSolverInfo& info) override;
    void debugDraw(btIDebugDraw*) override {}

private:
    std::vector<int> dof_links_;
    std::vector<double> gain_, target_velocity_;
    std::vector<StopRow> stops_;
    int rows_solved_ = 0;
    bool eliminated_ = false;
    const MultibodyMassMatrix* mass_ = nullptr;
};

}  // namespace fallrecon
