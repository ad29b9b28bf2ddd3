#pragma once
// The passive joint laws of every DOF of a body, resolved once at build time
// (coupled inputs "joint/dof" become global DOF indices), and the
// semi-implicit per-DOF torque the engine applies each step.

#include <vector>

#include "fallrecon/body_model.hpp"
#include "fallrecon/case.hpp"
#include "sim/multibody_layout.hpp"

namespace fallrecon {

struct DofLaw {
    const PassiveLaw* law = nullptr;
    DofRange range;
    double damping_Nm_s_per_rad = 0.0;
    std::vector<int> inputs;  // global DOF indices; inputs[0] is the DOF itself
    // A spline law's second derivatives at its knots, solved once here
    // instead of at every evaluation (bit-identical); empty otherwise.
    std::vector<double> spline_second_derivatives;
};

// Which parts of the laws act (SimulationSettings switches).
struct LawSwitches {
    bool passive_laws = true;
    bool joint_limits = true;
    bool joint_damping = true;
};

class JointLaws {
public:
    // Throws InputError naming the law input that does not resolve.
    JointLaws(const BodyModel& body, const MultibodyLayout& layout, LawSwitches switches);

    int dof_count() const { return static_cast<int>(dofs_.size()); }
    const DofLaw& dof(int i) const { return dofs_[i]; }

    // Elastic torque and local stiffness of DOF i at the angles q (all DOFs),
    // with the switches applied: the curve (law) and the hard stop beyond
    // the range can be switched off separately.
    LawSample elastic(int i, const std::vector<double>& q) const;
    bool beyond_range(int i, double q) const;

    double damping(int i) const { return switches_.joint_damping ? dofs_[i].damping_Nm_s_per_rad : 0.0; }

    // The curve alone (with its offset, no hard stop), for the energy
    // account; zero when the laws are switched off.
    LawSample curve(int i, const std::vector<double>& q) const;

    // Elastic energy of the curve of DOF i from 0 to q[i], the other inputs held at q
    // (Simpson's rule): the initial spring energy.
    double energy_from_zero(int i, const std::vector<double>& q) const;

    // Elastic energy stored in the curve of DOF i over one step, -integral
    // of tau dq from q0 to q1: Simpson's rule on each piece between the
    // kinks of the law (the range limits and zero), reusing the end-point
    // torques tau0, tau1 (from curve()).
    // Other inputs of coupled laws move linearly with the own angle.
    double energy_increment(int i, const std::vector<double>& q0, const std::vector<double>& q1, double tau0,
                            double tau1) const;

private:
    std::vector<DofLaw> dofs_;
    LawSwitches switches_;
};

// Semi-implicit torque of one DOF for a step h, the law sampled (torque
// tau_el, local stiffness k) at the predicted angle q + theta h qdot:
// tau = (tau_el - c qdot) / (1 + h m (c + theta h k)), with k clamped >= 0
// and m = (M^-1)_ii the DOF's inverse inertia. For a linear law this is
// tau = (tau(q) - (c + theta h k) qdot) / (1 + h m (c + theta h k)):
// theta = 1 is backward Euler in the spring (dissipates about h k qdot^2),
// theta = 1/2 the trapezoidal variant that conserves a linear spring's
// energy. One Newton step of the implicit update, diagonal in M^-1.
double semi_implicit_torque(const LawSample& elastic, double damping, double qdot, double inverse_inertia,
                            double h, double theta);

}  // namespace fallrecon
