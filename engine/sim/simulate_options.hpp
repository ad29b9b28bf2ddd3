#pragma once
// Engine-internal knobs of simulate() that are not case settings. The public
// simulate() uses the defaults; tests and benchmarks may vary them.

#include "fallrecon/simulation.hpp"
#include "sim/bullet_world.hpp"

namespace fallrecon {

struct EngineOptions {
    EngineConstants constants;
    // Impacts: a base step is split into this many substeps when a segment
    // approaches a surface faster than impact_speed_m_s and would reach it
    // within 1.5 base steps (or already touches it).
    bool adaptive_substeps = true;
    int impact_substeps = 4;
    double impact_speed_m_s = 0.3;
    // ... and, near or under load, a contact stiffer than that resolves
    // (segment on its contact law: rate sqrt(k/m), overdamped about k/c)
    // gets substeps of at most contact_rate_step / rate (0: off).
    double contact_rate_step = 0.2;
    // ... and keeps substepping while the last base step's largest contact
    // force on a segment exceeded this many body weights, or while a DOF
    // enters or sits in its hard stop faster than stop_rate_rad_s.
    double impact_force_body_weights = 6.0;
    double stop_rate_rad_s = 5.0;
    // Implicitness of the spring term inside the range (1/2: trapezoidal,
    // energy-conserving; 1: backward Euler). Beyond the range (hard stop)
    // the spring is always backward Euler.
    double spring_theta = 0.5;
    // DOFs in a hard stop as solver rows too (BulletWorld joint rows); off,
    // they keep the per-DOF formula and the coupled solve of the stops.
    bool stops_in_solver_rows = false;
    // SimulationSettings::rigid_stops: a DOF found past its limit (a solve
    // left short of convergence, a posture given beyond the range) is led
    // back at its penetration / this time, a physical time so that the
    // correction does not depend on the step (removing it within one step
    // is an elastic bounce whose size depends on where in the step the
    // limit was crossed).
    double rigid_stop_relaxation_s = 0.02;
    // The mass matrix M built every (sub)step (composite-rigid-body
    // algorithm, sim/multibody_mass_matrix.hpp): shared with the solver
    // that eliminates the joint rows, and factored on demand for the
    // formula's (M^-1)_ii at the current configuration. Off: (M^-1)_ii from
    // Bullet's articulated-body solves every inverse_inertia_refresh_steps
    // (sub)steps, of the previous step's configuration (the engine before
    // session 7), and the eliminating solver builds M itself.
    bool dense_inverse_mass = true;
    int inverse_inertia_refresh_steps = 10;
    // Solver iterations (at least) while a prescribed joint motion acts
    // (effects, docs/effects.md): its stiff rows need them to converge.
    int tracking_solver_iterations = 300;
};

SimulationResult simulate(const BodyModel& body, const Scene& scene, const InitialConditions& initial,
                          const SimulationSettings& settings, const EngineOptions& options);

}  // namespace fallrecon
