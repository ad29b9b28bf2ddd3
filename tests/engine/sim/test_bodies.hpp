#pragma once
// Small bodies built in code for the engine tests.

#include <string>
#include <vector>

#include "fallrecon/body_model.hpp"
#include "fallrecon/case.hpp"
#include "fallrecon/simulation.hpp"
#include "sim/simulate_options.hpp"

namespace fallrecon::test {

// Solid ellipsoid segment: frame at `origin` (body frame), COM and ellipsoid
// centre at `com` in the segment frame.
Segment ellipsoid_segment(const std::string& name, double mass, const Vec3& semi_axes, const Vec3& origin,
                          const Vec3& com);

Dof linear_dof(const std::string& name, const Vec3& axis, double lower_deg, double upper_deg, double k_Nm_per_rad,
               double damping);

BodyModel single_ellipsoid();          // one 5 kg ellipsoid "ball"
BodyModel pendulum(double k_Nm_per_rad = 20.0, double damping = 0.5, double lower_deg = -60, double upper_deg = 60,
                   double upper_mass_kg = 4.0);
BodyModel chain();                     // torso + spherical "neck" -> head, universal "shoulder" -> arm, revolute "elbow" -> forearm
BodyModel inverted_head_body();        // head below a torso: drops head first

Scene floor_scene(double stiffness = 2.0e5, double damping = 2.0e3);

// The android crouched (hips flexed and abducted, shoulders forward, elbows
// bent) and shoved forward at the torso: its arms land on its legs, so the
// fall has segment-segment contacts from about 0.55 s (on floor_scene()).
InitialConditions crouched_shove();
Scene empty_scene(bool gravity = true);

// A number as a --set value that reads back to the same double.
std::string exact(double v);

// The hard-stop models a case can choose (simulation.stop_rows,
// simulation.rigid_stops), set on a trial's settings.
enum class StopModel { formula, rows, rigid };
void use_stop_model(SimulationSettings& settings, StopModel model);

// The pendulum with a 40 kg upper link (so that the push bends the joint
// rather than spinning the pair) and its lower link shoved at about
// 30 rad/s into the joint's 30 deg upper limit, in the air, every step
// sampled; and the largest joint angle over such a run (rad).
constexpr double kShovedStopUpperDeg = 30.0;
SimulationResult pendulum_shoved_into_its_stop(StopModel model);
double largest_pendulum_angle(const SimulationResult& r);

// The chain dropped 1 m onto the floor tumbling at (2, 4, 0) rad/s, 3 s
// sampled at 1 kHz; and the largest growth over such a run of kinetic +
// gravity + spring energy beyond the energy put in (J).
SimulationResult tumbling_chain_drop(StopModel model, Integrator integrator = Integrator::semi_implicit_euler);
double largest_energy_growth(const SimulationResult& r);

// The chain tumbling 2 s in the air from 5 m at (3, 5, 1) rad/s, neck and
// shoulder bent, at 1/960 s unless told, with no contacts, damping or joint limits and
// no rest: its mechanical energy should stay what it was. And the largest
// change of kinetic + gravity + spring energy over a run from its first
// sample (J).
SimulationResult chain_tumbling_in_the_air(bool gravity, Integrator integrator = Integrator::semi_implicit_euler,
                                           const EngineOptions& options = {}, double step_s = 1.0 / 960.0);
double largest_energy_change(const SimulationResult& r);
// The largest distance between the two runs' final segment COMs (m).
double largest_final_com_distance(const SimulationResult& a, const SimulationResult& b);

// Expects the two runs' contact events to be the same (pairs, order, peak
// forces to 1e-6 relative); returns how many are between two segments.
int expect_same_contacts(const SimulationResult& a, const SimulationResult& b);

// Expects the two runs to end the same to the last bit: status, end time,
// final COMs, every contact event's pair, peak force and impulse, head force.
void expect_bit_identical(const SimulationResult& a, const SimulationResult& b, const char* name);

// The stairwell benchmark fall (cases/examples/stairwell_fall.json) with
// the given overrides (e.g. "simulation.max_time_s=0.35") and options.
SimulationResult stairwell_example_fall(const std::vector<std::string>& overrides, const EngineOptions& options);

}  // namespace fallrecon::test
