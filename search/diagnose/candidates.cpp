#include "search/diagnose/candidates.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

namespace fallrecon::diagnose {
namespace {

using nlohmann::json;

// "joint/dof" or "joint" (its DOF 0) -> joint and DOF name.
std::pair<const Joint*, std::string> find_dof(const BodyModel& body, const std::string& location) {
    const auto slash = location.find('/');
    const std::string joint_name = location.substr(0, slash);
    const Joint* joint = body.find_joint(joint_name);
    if (!joint || joint->dofs.empty()) throw std::invalid_argument("no joint '" + joint_name + "' with DOFs");
    if (slash == std::string::npos) return {joint, joint->dofs.front().name};
    const std::string dof = location.substr(slash + 1);
    for (const Dof& d : joint->dofs)
        if (d.name == dof) return {joint, dof};
    throw std::invalid_argument("joint '" + joint_name + "' has no DOF '" + dof + "'");
}

const Surface& find_surface(const Scene& scene, const std::string& name) {
    for (const Surface& s : scene.surfaces)
        if (s.name == name) return s;
    throw std::invalid_argument("no surface '" + name + "'");
}

double clamp_to(double v, double lo, double hi) { return std::min(hi, std::max(lo, v)); }

// The name a location filter compares: the segment, joint or surface.
std::string location_key(const std::string& location) { return location.substr(0, location.find('/')); }

}  // namespace

const std::vector<std::string>& proposed_types() {
    static const std::vector<std::string> types = {"push",           "joint_kelvin_voigt", "joint_torque_pulse",
                                                   "contact_compliance", "surface_friction", "segment_inertia",
                                                   "limb_inertia",   "initial_angular_velocity"};
    return types;
}

std::vector<std::string> distal_segments(const BodyModel& body, const std::string& joint_name) {
    const Joint* joint = body.find_joint(joint_name);
    if (!joint) throw std::invalid_argument("no joint '" + joint_name + "'");
    // Breadth-first from the child over the joints whose parent is already
    // in the subtree; `seen` stops a malformed (cyclic) body from looping.
    std::set<std::string> in_subtree = {joint->child};
    std::vector<std::string> frontier = {joint->child};
    while (!frontier.empty()) {
        std::vector<std::string> next;
        for (const std::string& parent : frontier)
            for (const Joint& j : body.joints)
                if (j.parent == parent && in_subtree.insert(j.child).second) next.push_back(j.child);
        frontier = std::move(next);
    }
    std::vector<std::string> out;
    for (const Segment& s : body.segments)
        if (in_subtree.count(s.name)) out.push_back(s.name);
    return out;
}

bool is_limb_joint(const BodyModel& body, const std::string& joint) {
    const std::vector<std::string> segments = distal_segments(body, joint);
    return segments.size() >= 2 && std::find(segments.begin(), segments.end(), body.root) == segments.end();
}

Candidate make_candidate(const std::string& type, const std::string& location, const BodyModel& body,
                         const Scene& scene, double data_end_s, const CandidateOptions& options, double event_time_s) {
    Candidate c;
    c.type = type;
    c.location = location;
    c.id = type + ":" + location;
    const double end = std::max(0.1, data_end_s);
    if (type == "push") {
        if (body.segment_index(location) < 0) throw std::invalid_argument("no segment '" + location + "'");
        const double j = options.push_impulse_max_Ns;
        double lo = 0.02, hi = 0.8 * end, start = 0.4 * end;
        if (event_time_s >= 0.0) {
            // A departure window starts within a few samples of a push strong
            // enough to matter (2 mm noise: a 15 N s push on the torso is seen in ~10 ms).
            lo = std::max(0.0, event_time_s - 0.1);
            hi = std::min(end, event_time_s + 0.02);
            start = clamp_to(event_time_s - 0.02, lo, hi);
        }
        c.parameters = {{"impulse_x_Ns", "N s", -j, j, 0.0}, {"impulse_y_Ns", "N s", -j, j, 0.0}, {"time_s", "s", lo, hi, start}};
        c.focus_end_s = hi + 0.25;
        const std::string segment = location;
        const double step = options.step_s;
        c.make_effect = [segment, step](const std::vector<double>& p) {
            const double magnitude = std::hypot(p[0], p[1]);
            const json direction = magnitude > 1e-9 ? json::array({p[0] / magnitude, p[1] / magnitude, 0.0})
                                                    : json::array({1.0, 0.0, 0.0});
            const double t = std::max(0.0, p[2]);
            // Steps k h and (k + 1) h bracket t; the push acts at the step at or after its time_s.
            const double k = std::floor(t / step + 1e-9);
            const double f = std::clamp(t / step - k, 0.0, 1.0);
            json out = json::array();
            auto push = [&](double share, double time) {
                if (share > 1e-12)
                    out.push_back(json{{"type", "push"}, {"segment", segment}, {"direction", direction},
                                       {"impulse_Ns", magnitude * share}, {"time_s", time}});
            };
            push(1.0 - f, k * step);
            push(f, (k + 1.0) * step);
            if (out.empty()) push(1.0, t);  // no impulse: one push of 0 (keeps the effect visible)
            return out;
        };
    } else if (type == "joint_kelvin_voigt") {
        const auto [joint, dof] = find_dof(body, location);
        c.location = joint->name + "/" + dof;
        c.id = type + ":" + c.location;
        c.parameters = {{"stiffness_Nm_per_deg", "N m/deg", 0.0, options.stiffness_max_Nm_per_deg, 0.0}};
        const std::string joint_name = joint->name, dof_name = dof;
        c.make_effect = [joint_name, dof_name](const std::vector<double>& p) {
            return json::array({json{{"type", "joint_kelvin_voigt"}, {"joint", joint_name}, {"dof", dof_name},
                        {"stiffness_Nm_per_deg", std::max(0.0, p[0])}, {"reference_deg", 0.0}}});
        };
    } else if (type == "joint_torque_pulse") {
        const auto [joint, dof] = find_dof(body, location);
        c.location = joint->name + "/" + dof;
        c.id = type + ":" + c.location;
        const double t0 = event_time_s >= 0.0 ? event_time_s : 0.2 * end;
        const double lo = std::max(0.0, t0 - 0.1), hi = std::min(end, t0 + 0.05);
        const double t = options.torque_max_Nm;
        c.parameters = {{"torque_Nm", "N m", -t, t, 0.0}, {"start_s", "s", lo, hi, clamp_to(t0, lo, hi)}};
        c.focus_end_s = hi + 0.35;
        const std::string joint_name = joint->name, dof_name = dof;
        c.make_effect = [joint_name, dof_name](const std::vector<double>& p) {
            return json::array({json{{"type", "joint_torque_pulse"}, {"joint", joint_name}, {"dof", dof_name},
                        {"torque_Nm", p[0]}, {"start_s", std::max(0.0, p[1])}, {"duration_s", 0.1}}});
        };
    } else if (type == "contact_compliance") {
        const Surface& s = find_surface(scene, location);
        const std::string surface = s.name;
        if (s.material.law == ContactLawType::cubic) {
            // The cubic law's own stiffness: the linear one is not used on such a surface.
            const double k0 = std::log10(s.material.cubic_stiffness_N_per_m3);
            c.parameters = {{"log10_cubic_stiffness_N_per_m3", "log10 N/m^3", k0 - 2.0, k0 + 0.5, k0}};
            c.make_effect = [surface](const std::vector<double>& p) {
                return json::array({json{{"type", "contact_compliance"},
                                         {"surface", surface},
                                         {"cubic_stiffness_N_per_m3", std::pow(10.0, p[0])}}});
            };
        } else {
            const double k0 = std::log10(s.material.stiffness_N_per_m);
            c.parameters = {{"log10_stiffness_N_per_m", "log10 N/m", k0 - 2.0, k0 + 0.5, k0}};
            c.make_effect = [surface](const std::vector<double>& p) {
                return json::array(
                    {json{{"type", "contact_compliance"}, {"surface", surface}, {"stiffness_N_per_m", std::pow(10.0, p[0])}}});
            };
        }
    } else if (type == "surface_friction") {
        const Surface& s = find_surface(scene, location);
        c.parameters = {{"friction", "1", 0.05, 1.5, clamp_to(s.material.friction, 0.05, 1.5)}};
        const std::string surface = s.name;
        c.make_effect = [surface](const std::vector<double>& p) {
            return json::array({json{{"type", "surface_friction"}, {"surface", surface}, {"friction", std::max(0.0, p[0])}}});
        };
    } else if (type == "segment_inertia") {
        if (body.segment_index(location) < 0) throw std::invalid_argument("no segment '" + location + "'");
        c.parameters = {{"mass_scale", "1", options.mass_scale_min, options.mass_scale_max, 1.0}};
        const std::string segment = location;
        c.make_effect = [segment](const std::vector<double>& p) {
            return json::array({json{{"type", "segment_inertia"}, {"segment", segment}, {"mass_scale", std::max(1e-3, p[0])}}});
        };
    } else if (type == "limb_inertia") {
        // One mass error shared by a whole limb (e.g. an arm's inertia taken
        // from population percentages, seed 002): one scale, so it costs one
        // parameter where per-segment scales would let one segment stand in
        // for the limb (one forearm at +51 % for arms at +30 %, measured).
        // "left_shoulder+right_shoulder": both limbs with one scale (both
        // arms' inertia from the same percentages).
        std::vector<std::string> segments;
        std::set<std::string> seen;
        for (std::size_t from = 0;;) {
            const std::size_t plus = location.find('+', from);
            const std::string joint = location.substr(from, plus == std::string::npos ? std::string::npos : plus - from);
            const std::vector<std::string> limb = distal_segments(body, joint);
            if (!is_limb_joint(body, joint))
                throw std::invalid_argument("joint '" + joint + "' carries " + std::to_string(limb.size()) +
                                            " segment(s) distal to it; limb_inertia needs at least 2 and not the root "
                                            "(one segment: segment_inertia)");
            for (const std::string& s : limb)
                if (!seen.insert(s).second)
                    throw std::invalid_argument("limbs '" + location + "' share segment '" + s + "'");
            segments.insert(segments.end(), limb.begin(), limb.end());
            if (plus == std::string::npos) break;
            from = plus + 1;
        }
        c.parameters = {{"mass_scale", "1", options.mass_scale_min, options.mass_scale_max, 1.0}};
        std::string members;
        for (const std::string& s : segments) members += (members.empty() ? "" : ", ") + s;
        c.origin = "one mass scale for the segments distal to " + location + " (" + members + ")";
        c.make_effect = [segments](const std::vector<double>& p) {
            json out = json::array();
            for (const std::string& segment : segments)
                out.push_back(json{{"type", "segment_inertia"}, {"segment", segment}, {"mass_scale", std::max(1e-3, p[0])}});
            return out;
        };
    } else if (type == "initial_angular_velocity") {
        if (body.base == BaseType::fixed)
            throw std::invalid_argument("a body with a fixed base has no whole-body angular velocity");
        const double w = options.spin_max_deg_s;
        c.location = "body";
        c.id = type + ":body";
        c.parameters = {{"wx_deg_s", "deg/s", -w, w, 0.0}, {"wy_deg_s", "deg/s", -w, w, 0.0}, {"wz_deg_s", "deg/s", -w, w, 0.0}};
        c.make_effect = [](const std::vector<double>& p) {
            return json::array({json{{"type", "initial_angular_velocity"}, {"angular_velocity_deg_s", json::array({p[0], p[1], p[2]})}}});
        };
    } else {
        throw std::invalid_argument("the diagnosis proposes no effect of type '" + type + "'");
    }
    return c;
}

std::vector<Candidate> propose_candidates(const BodyModel& body, const Scene& scene, const MeasuredData& data,
                                          const SimulationResult& baseline, const ResidualSummary& residuals,
                                          const IdResiduals* id, double data_end_s, const CandidateOptions& options) {
    auto wanted_type = [&](const std::string& type) {
        return options.types.empty() || std::find(options.types.begin(), options.types.end(), type) != options.types.end();
    };
    auto wanted_location = [&](const std::string& location) {
        if (options.locations.empty()) return true;
        const std::string key = location_key(location);
        return std::find(options.locations.begin(), options.locations.end(), key) != options.locations.end() ||
               std::find(options.locations.begin(), options.locations.end(), location) != options.locations.end();
    };
    std::vector<Candidate> out;
    std::set<std::string> ids;
    auto add = [&](const std::string& type, const std::string& location, const std::string& origin, double event) {
        if (!wanted_type(type) || !wanted_location(location)) return;
        Candidate c = make_candidate(type, location, body, scene, data_end_s, options, event);
        if (!ids.insert(c.id).second) return;
        c.origin = c.origin.empty() ? origin : origin + ": " + c.origin;
        out.push_back(std::move(c));
    };

    // Segments in order of their first departure window (position and force channels).
    std::map<std::string, double> first_departure;
    for (const auto& [name, window] : residuals.windows) {
        const MeasuredChannel* channel = data.find(name);
        if (!channel || channel->kind == ChannelKind::scalar || channel->kind == ChannelKind::joint_angle) continue;
        std::string segment = channel->subject;
        if (channel->kind == ChannelKind::marker) {
            const auto m = data.markers.find(channel->subject);
            if (m == data.markers.end()) continue;
            segment = m->second.segment;
        }
        if (body.segment_index(segment) < 0) continue;
        auto [it, inserted] = first_departure.emplace(segment, window.start_s);
        if (!inserted) it->second = std::min(it->second, window.start_s);
    }
    std::vector<std::pair<double, std::string>> departing;
    for (const auto& [segment, t] : first_departure) departing.emplace_back(t, segment);
    std::sort(departing.begin(), departing.end());

    // The inverse-dynamics DOFs missing a torque outside contact, most significant first.
    std::vector<std::pair<std::string, double>> id_dofs;
    if (id) {
        for (const auto& [name, window] : id->windows) {
            if (name.rfind("root/", 0) == 0 || window.in_contact) continue;
            if (std::any_of(id_dofs.begin(), id_dofs.end(), [&](const auto& d) { return d.first == name; })) continue;
            if (static_cast<int>(id_dofs.size()) >= options.id_dofs) break;
            id_dofs.emplace_back(name, window.start_s);
        }
    }

    if (!options.only.empty()) {
        for (const std::string& id_text : options.only) {
            const auto colon = id_text.find(':');
            if (colon == std::string::npos) throw std::invalid_argument("a candidate 'type:location', got '" + id_text + "'");
            const std::string type = id_text.substr(0, colon), location = id_text.substr(colon + 1);
            double event = -1.0;
            if (type == "push") {
                const auto it = first_departure.find(location);
                event = it != first_departure.end() ? it->second : departing.empty() ? -1.0 : departing.front().first;
            } else if (type == "joint_torque_pulse") {
                for (const auto& [dof, t] : id_dofs)
                    if (dof == location) event = t;
            }
            Candidate c = make_candidate(type, location, body, scene, data_end_s, options, event);
            if (!ids.insert(c.id).second) continue;
            c.origin = c.origin.empty() ? "requested" : "requested: " + c.origin;
            out.push_back(std::move(c));
        }
        return out;
    }

    // push
    int pushes = 0;
    for (const auto& [t, segment] : departing) {
        if (pushes >= options.push_segments) break;
        const std::size_t before = out.size();
        add("push", segment, "departure windows: " + segment + " departs first at " + std::to_string(t) + " s", t);
        pushes += out.size() > before ? 1 : 0;
    }
    const std::string default_push = body.segment_index("central_torso") >= 0 ? "central_torso" : body.root;
    const double default_time = departing.empty() ? -1.0 : departing.front().first;
    add("push", default_push, "catalogue", default_time);

    // joint_kelvin_voigt
    for (const auto& [dof, t] : id_dofs) add("joint_kelvin_voigt", dof, "inverse dynamics: " + dof + " lacks a torque", -1.0);
    for (const Joint& joint : body.joints) {
        const bool leg = joint.name.find("knee") != std::string::npos || joint.name.find("ankle") != std::string::npos ||
                         joint.name.find("hip") != std::string::npos;
        if (leg && !joint.dofs.empty()) add("joint_kelvin_voigt", joint.name + "/" + joint.dofs.front().name, "catalogue", -1.0);
    }
    // joint_torque_pulse (only where the inverse dynamics says when)
    for (const auto& [dof, t] : id_dofs)
        add("joint_torque_pulse", dof, "inverse dynamics: " + dof + " lacks a torque from " + std::to_string(t) + " s", t);

    // surfaces the baseline touches
    std::vector<std::string> touched;
    for (const Surface& s : scene.surfaces)
        for (const ContactEvent& e : baseline.contacts)
            if (e.other == s.name && body.segment_index(e.other) < 0) {
                touched.push_back(s.name);
                break;
            }
    for (const std::string& s : touched) add("contact_compliance", s, "catalogue: the body touches " + s, -1.0);
    for (const std::string& s : touched) add("surface_friction", s, "catalogue: the body touches " + s, -1.0);
    for (const Segment& s : body.segments) add("segment_inertia", s.name, "catalogue", -1.0);
    for (const Joint& j : body.joints) {
        if (!is_limb_joint(body, j.name)) continue;
        add("limb_inertia", j.name, "catalogue", -1.0);
    }
    if (body.base != BaseType::fixed) add("initial_angular_velocity", "body", "catalogue", -1.0);
    return out;
}

}  // namespace fallrecon::diagnose
