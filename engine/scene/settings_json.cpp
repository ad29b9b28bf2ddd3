// The simulation section: step, solver, time limit, sampling, switches, rest.
#include "scene/case_sections.hpp"

namespace fallrecon {

std::string integrator_name(Integrator integrator) {
    return integrator == Integrator::midpoint ? "midpoint" : "semi_implicit_euler";
}

}  // namespace fallrecon

namespace fallrecon::scene_detail {

SimulationSettings read_settings(const Located& s) {
    SimulationSettings r;
    r.step_s = s.number_or("step_s", r.step_s);
    if (!(r.step_s > 0.0)) s.child("step_s").fail("a time step > 0 s");
    r.solver_iterations = s.integer_or("solver_iterations", r.solver_iterations);
    if (r.solver_iterations < 1) s.child("solver_iterations").fail("solver iterations >= 1");
    r.max_time_s = s.number_or("max_time_s", r.max_time_s);
    if (!(r.max_time_s > 0.0)) s.child("max_time_s").fail("a time limit > 0 s");
    if (r.step_s > r.max_time_s) s.child("step_s").fail("a time step no longer than max_time_s");
    r.sample_rate_hz = s.number_or("sample_rate_hz", r.sample_rate_hz);
    if (!(r.sample_rate_hz > 0.0)) s.child("sample_rate_hz").fail("a sample rate > 0 Hz");
    r.self_collision = s.boolean_or("self_collision", r.self_collision);
    r.joint_damping = s.boolean_or("joint_damping", r.joint_damping);
    r.joint_limits = s.boolean_or("joint_limits", r.joint_limits);
    r.passive_laws = s.boolean_or("passive_laws", r.passive_laws);
    r.contacts = s.boolean_or("contacts", r.contacts);
    r.contact_resolution = s.number_or("contact_resolution", r.contact_resolution);
    r.single_point_contacts = s.boolean_or("single_point_contacts", r.single_point_contacts);
    r.stop_rows = s.boolean_or("stop_rows", r.stop_rows);
    r.rigid_stops = s.boolean_or("rigid_stops", r.rigid_stops);
    const std::string integrator = s.string_or("integrator", integrator_name(r.integrator));
    if (integrator == "midpoint") r.integrator = Integrator::midpoint;
    else if (integrator == "semi_implicit_euler") r.integrator = Integrator::semi_implicit_euler;
    else s.child("integrator").fail("integrator \"semi_implicit_euler\" or \"midpoint\", got '" + integrator + "'");
    if (!(r.contact_resolution >= 0.0))
        s.child("contact_resolution").fail("a contact resolution (largest h * rate per substep) >= 0, 0 for the default rule");
    if (s.has("rest")) {
        const Located rest = s.child("rest");
        r.rest.kinetic_energy_J = rest.number_or("kinetic_energy_J", r.rest.kinetic_energy_J);
        if (!(r.rest.kinetic_energy_J > 0.0)) rest.child("kinetic_energy_J").fail("a rest kinetic-energy threshold > 0 J");
        r.rest.hold_s = rest.number_or("hold_s", r.rest.hold_s);
        if (r.rest.hold_s < 0.0) rest.child("hold_s").fail("a rest hold time >= 0 s");
        r.rest.min_time_s = rest.number_or("min_time_s", r.rest.min_time_s);
        if (!(r.rest.min_time_s >= 0.0)) rest.child("min_time_s").fail("a time >= 0 s");
    }
    r.energy_growth_tolerance_J = s.number_or("energy_growth_tolerance_J", r.energy_growth_tolerance_J);
    if (!(r.energy_growth_tolerance_J > 0.0))
        s.child("energy_growth_tolerance_J").fail("an energy growth tolerance > 0 J");
    return r;
}

nlohmann::json settings_to_json(const SimulationSettings& s) {
    return {{"step_s", s.step_s},
            {"solver_iterations", s.solver_iterations},
            {"max_time_s", s.max_time_s},
            {"sample_rate_hz", s.sample_rate_hz},
            {"self_collision", s.self_collision},
            {"joint_damping", s.joint_damping},
            {"joint_limits", s.joint_limits},
            {"passive_laws", s.passive_laws},
            {"contacts", s.contacts},
            {"contact_resolution", s.contact_resolution},
            {"single_point_contacts", s.single_point_contacts},
            {"stop_rows", s.stop_rows},
            {"rigid_stops", s.rigid_stops},
            {"integrator", integrator_name(s.integrator)},
            {"rest", {{"kinetic_energy_J", s.rest.kinetic_energy_J}, {"hold_s", s.rest.hold_s}, {"min_time_s", s.rest.min_time_s}}},
            {"energy_growth_tolerance_J", s.energy_growth_tolerance_J}};
}

}  // namespace fallrecon::scene_detail
