// simulate(): one fall of a body in a Bullet world, from initial conditions
// to rest (or the time limit). See docs/engine.md for the design.

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/LU>

#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include "body/degrees.hpp"
#include "fallrecon/error.hpp"
#include "sim/body_state.hpp"
#include "sim/contact_recorder.hpp"
#include "sim/hic.hpp"
#include "sim/implicit_joint_rows.hpp"
#include "sim/joint_drives.hpp"
#include "sim/joint_laws.hpp"
#include "sim/multibody_bias_forces.hpp"
#include "sim/multibody_mass_matrix.hpp"
#include "sim/simulate_options.hpp"
#include "sim/spd_factor.hpp"

namespace fallrecon {
namespace {

constexpr double kStandardGravity = 9.80665;

btVector3 bt(const Vec3& v) { return btVector3(v.x(), v.y(), v.z()); }

Mat3 xyz_intrinsic(const Vec3& a) {
    return (Eigen::AngleAxisd(a.x(), Vec3::UnitX()) * Eigen::AngleAxisd(a.y(), Vec3::UnitY()) *
            Eigen::AngleAxisd(a.z(), Vec3::UnitZ()))
        .toRotationMatrix();
}

std::string format_number(double x) {
    std::ostringstream out;
    out.precision(4);
    out << x;
    return out.str();
}

void check_settings(const SimulationSettings& s) {
    auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
    if (!positive(s.step_s)) throw InputError("", "/settings/step_s", "a step > 0 s");
    if (!(s.max_time_s >= 0.0) || !std::isfinite(s.max_time_s)) throw InputError("", "/settings/max_time_s", "a time >= 0 s");
    if (!positive(s.sample_rate_hz)) throw InputError("", "/settings/sample_rate_hz", "a rate > 0 Hz");
    if (s.solver_iterations < 1) throw InputError("", "/settings/solver_iterations", "at least 1 iteration");
}

// Where each segment's ellipsoid is, for impact prediction.
struct EllipsoidGeometry {
    bool present = false;
    Vec3 semi_axes = Vec3::Zero();
    Mat3 rotation = Mat3::Identity();     // ellipsoid axes in the segment frame
    Vec3 center_from_com = Vec3::Zero();  // segment frame
    double bound = 0.0;                   // largest semi-axis
};

class Trial {
public:
    Trial(const BodyModel& body, const Scene& scene, const InitialConditions& initial,
          const SimulationSettings& settings, const EngineOptions& options)
        : body_(body), scene_(scene), initial_(initial), settings_(settings), options_(options),
          layout_(make_multibody_layout(body, options.constants.dummy)),
          laws_(body, layout_, {settings.passive_laws, settings.joint_limits, settings.joint_damping}),
          drives_(body, layout_, initial.drives),
          world_(body, layout_, scene, settings, options.constants), mb_(world_.multibody()), state_(body, layout_),
          contacts_(body, scene) {
        n_dofs_ = layout_.dof_count();
        // Bullet's RK4 option computes the whole step's position change
        // itself, which a midpoint step's two halves cannot share.
        if (midpoint_ && options.constants.use_rk4)
            throw InputError("", "/settings/integrator", "semi_implicit_euler with the engine's RK4 option (midpoint steps are their own scheme)");
        world_.set_midpoint(midpoint_);
        elastic_.resize(n_dofs_);
        theta_.resize(n_dofs_);
        q_lin_.resize(n_dofs_);
        stop_predicted_.assign(n_dofs_, 0);
        inverse_inertia_.assign(n_dofs_, 0.0);
        joint_inverse_inertia_ = Eigen::MatrixXd::Zero(n_dofs_, n_dofs_);
        rhs_.resize(n_dofs_);
        implicit_gain_.resize(n_dofs_);
        torque_.resize(n_dofs_);
        drive_rhs_.assign(n_dofs_, 0.0);
        drive_gain_.assign(n_dofs_, 0.0);
        drive_qdot_start_.assign(n_dofs_, 0.0);
        in_row_.assign(n_dofs_, 0);
        stiff_spring_.assign(n_dofs_, 0);
        // The case's push and the effects' pushes are handled alike.
        if (initial.push.enabled) pushes_.push_back(initial.push);
        for (const Push& p : initial.drives.pushes) pushes_.push_back(p);
        push_done_.assign(pushes_.size(), false);
        head_ = body.segment_index("head");
        geometry_.resize(body.segments.size());
        for (std::size_t s = 0; s < body.segments.size(); ++s) {
            const Ellipsoid& e = body.segments[s].ellipsoid;
            EllipsoidGeometry& g = geometry_[s];
            g.present = e.semi_axes_m.minCoeff() > 0.0 && body.segments[s].collides;
            g.semi_axes = e.semi_axes_m;
            g.rotation = xyz_intrinsic(e.rotation_deg * (M_PI / 180.0));
            g.center_from_com = e.center_m - body.segments[s].com_m;
            g.bound = e.semi_axes_m.maxCoeff();
        }
        motion_.resize(body.segments.size());
        for (const Surface& surface : scene.surfaces) surface_rotation_.push_back(xyz_intrinsic(surface.rotation_rad));
        gravity_ = scene.gravity_m_s2;
        body_weight_ = body.total_mass_kg() * gravity_.norm();
        find_stiff_contacts();
    }

    SimulationResult run();

private:
    void set_initial_state();
    void refresh_inverse_inertia();
    double inverse_inertia(int d);
    void update_elastic();
    double spring_energy_at_start() const;
    bool impact_ahead(double h) const;
    void find_stiff_contacts();
    double stiff_contact_rate(double h) const;
    void do_step(double h);
    bool engine_velocity_step_allowed();
    bool velocity_step(double h);
    void predict_midpoint_velocity(double h);
    void apply_instant_push(std::size_t i);
    bool instant_push(std::size_t i) const {
        return pushes_[i].kind == PushKind::velocity_change || pushes_[i].duration_s <= 0.0;
    }
    void add_drive_torques(double h);
    void add_stop_row(int dof, double h);
    void sample(double t);
    bool state_is_finite() const;
    double mechanical_energy() const { return state_.kinetic_energy() + state_.potential_energy(gravity_) + spring_; }
    int segment_link(int s) const { return layout_.segments[s].link; }
    void apply_point_impulse(int segment, const Vec3& direction, double impulse);
    double effective_inverse_mass(int segment, const Vec3& direction);

    const BodyModel& body_;
    const Scene& scene_;
    const InitialConditions& initial_;
    const SimulationSettings& settings_;
    const EngineOptions& options_;
    MultibodyLayout layout_;
    JointLaws laws_;
    JointDrives drives_;
    BulletWorld world_;
    btMultiBody& mb_;
    BodyState state_;
    ContactRecorder contacts_;
    std::vector<EllipsoidGeometry> geometry_;
    std::vector<Mat3> surface_rotation_;  // boxes: world from box frame
    std::vector<SegmentMotion> motion_;   // per segment, before the step (speculative contacts)
    // Segments whose contact with some surface is faster than the substep
    // rule lets go unresolved (find_stiff_contacts), and that contact's rate (1/s).
    std::vector<std::pair<int, double>> stiff_contacts_;
    // With contact_resolution set and self-collision on: for each segment,
    // the segments it may touch (not joined, not excluded), whose approach
    // also calls for the resolved substeps.
    std::vector<std::vector<int>> self_partners_;
    // A segment's bounding sphere: its centre and a bound on its points' speed.
    struct SphereMotion {
        Vec3 center = Vec3::Zero();
        double speed = 0.0;
    };
    SphereMotion bounding_sphere_motion(int segment) const;
    mutable std::vector<SphereMotion> sphere_motion_;  // per segment, this call's (segment pairs only)
    double contact_rate_step_ = 0.0;  // largest h * rate per substep for them
    Vec3 gravity_;
    int n_dofs_ = 0;
    int head_ = -1;

    std::vector<LawSample> elastic_;  // curves at the current angles, for the energy account
    std::vector<double> theta_;
    std::vector<double> q_before_;
    std::vector<LawSample> elastic_before_;
    std::vector<double> q_lin_;
    std::vector<double> stop_probe_;  // the angles with a stop's DOF at its predicted penetration
    std::vector<char> stop_predicted_;  // in its stop now or by the end of the step
    std::vector<double> inverse_inertia_;
    Eigen::MatrixXd joint_inverse_inertia_;  // (M^-1) joint block, base free
    MultibodyMassMatrix mass_;
    SpdFactor mass_factor_;
    MultibodyBiasForces bias_;
    Eigen::VectorXd bias_rhs_;
    // Midpoint steps: the generalised velocity at the last (sub)step's start
    // and that step's length (none yet, or a push in between: empty), and
    // the velocity predicted for this step's middle (empty: the start's).
    std::vector<btScalar> previous_velocity_, midpoint_velocity_;
    double previous_step_s_ = 0.0;
    std::vector<double> acceleration_;
    bool dense_ = false;          // this (sub)step's M is built (else Bullet's refreshed solves)
    bool mass_factored_ = false;  // ... and factored
    std::vector<char> inverse_known_;  // (M^-1)_dd and its column computed this (sub)step
    std::vector<double> column_;
    std::vector<double> rhs_, implicit_gain_, torque_;
    // The active drives' terms of this step (explicit part, implicit gain,
    // start velocity), for their work: tau_d = rhs - G (qdot_new - qdot_start).
    std::vector<double> drive_rhs_, drive_gain_, drive_qdot_start_;
    std::vector<char> in_row_;        // this step, the DOF was a solver row (else the formula)
    std::vector<char> stiff_spring_;  // a Kelvin-Voigt spring too stiff for a row: treated as a stop
    std::vector<int> coupled_;
    int steps_since_refresh_ = 0;
    btAlignedObjectArray<btScalar> scratch_r_;
    btAlignedObjectArray<btVector3> scratch_v_;
    btAlignedObjectArray<btMatrix3x3> scratch_m_;

    double t_ = 0.0;
    double body_weight_ = 0.0;
    double step_peak_contact_force_ = 0.0;
    double last_peak_contact_force_ = 0.0;
    long steps_ = 0;
    long substeps_taken_ = 0;
    const bool midpoint_ = settings_.integrator == Integrator::midpoint;
    double spring_ = 0.0;
    double input_ = 0.0;
    double largest_stop_penetration_ = 0.0;  // rad, over the stop rows of the trial
    double initial_energy_ = 0.0;
    std::vector<Push> pushes_;
    std::vector<bool> push_done_;
    struct SpreadPush {
        int segment = -1;
        Vec3 force = Vec3::Zero(), v_before = Vec3::Zero();
    };
    std::vector<SpreadPush> spread_;  // this step's spread pushes (reused, no allocation per step)
    Vec3 head_velocity_ = Vec3::Zero();
    std::vector<double> head_t_, head_a_g_;
    double head_peak_ = 0.0;
    std::vector<TrajectorySample> trajectory_;
};

void Trial::set_initial_state() {
    if (initial_.push.enabled && body_.segment_index(initial_.push.segment) < 0)
        throw InputError("", "/initial/push/segment", "the name of one of the body's segments");
    if (initial_.push.enabled && !(initial_.push.direction.norm() > 0.0))
        throw InputError("", "/initial/push/direction", "a non-zero direction");
    for (std::size_t i = 0; i < initial_.drives.pushes.size(); ++i)
        if (body_.segment_index(initial_.drives.pushes[i].segment) < 0 || !(initial_.drives.pushes[i].direction.norm() > 0.0))
            throw InputError("", "/initial/drives/pushes/" + std::to_string(i), "a push on a segment of the body, non-zero direction");
    // Posture: joint name -> one angle per DOF; standing otherwise.
    for (const auto& [name, angles] : initial_.posture_rad) {
        int joint = -1;
        for (std::size_t j = 0; j < body_.joints.size(); ++j)
            if (body_.joints[j].name == name) joint = static_cast<int>(j);
        if (joint < 0) throw InputError("", "/initial/posture/" + name, "the name of one of the body's joints");
        if (angles.size() != body_.joints[joint].dofs.size())
            throw InputError("", "/initial/posture/" + name,
                             std::to_string(body_.joints[joint].dofs.size()) + " angles (one per DOF)");
        for (std::size_t k = 0; k < angles.size(); ++k) {
            if (!std::isfinite(angles[k])) throw InputError("", "/initial/posture/" + name, "finite angles");
            mb_.setJointPos(layout_.joint_links[joint][k], angles[k]);
        }
    }
    // Joint rates (measured initial conditions): added to the base's motion.
    for (const auto& [name, rates] : initial_.joint_velocity_rad_s) {
        int joint = -1;
        for (std::size_t j = 0; j < body_.joints.size(); ++j)
            if (body_.joints[j].name == name) joint = static_cast<int>(j);
        if (joint < 0) throw InputError("", "/initial/joint_velocity_deg_s/" + name, "the name of one of the body's joints");
        if (rates.size() != body_.joints[joint].dofs.size())
            throw InputError("", "/initial/joint_velocity_deg_s/" + name,
                             std::to_string(body_.joints[joint].dofs.size()) + " rates (one per DOF)");
        for (std::size_t k = 0; k < rates.size(); ++k) {
            if (!std::isfinite(rates[k])) throw InputError("", "/initial/joint_velocity_deg_s/" + name, "finite rates");
            mb_.setJointVel(layout_.joint_links[joint][k], rates[k]);
        }
    }
    const bool fixed_base = body_.base == BaseType::fixed;
    if (fixed_base && (initial_.linear_velocity_m_s.norm() > 0.0 || initial_.angular_velocity_rad_s.norm() > 0.0))
        throw InputError("", "/initial/linear_velocity_m_s",
                         "no whole-body velocity for a body with a fixed base (give joint rates instead)");
    if (fixed_base && initial_.push.enabled && initial_.push.kind == PushKind::velocity_change && initial_.push.whole_body)
        throw InputError("", "/initial/push/whole_body", "false for a body with a fixed base (the root cannot move)");
    // Root orientation: the body frame turned by the heading about world z.
    const int root = layout_.root_segment;
    const Segment& root_segment = body_.segments[root];
    const Mat3 heading = Eigen::AngleAxisd(initial_.heading_rad, Vec3::UnitZ()).toRotationMatrix();
    const Mat3 base_rotation = heading * layout_.segments[root].principal;
    Eigen::Quaterniond q(base_rotation);
    q.normalize();
    const Vec3 body_origin(initial_.x_m, initial_.y_m, 0.0);
    Vec3 base_position = body_origin + heading * (root_segment.origin_m + root_segment.com_m);
    mb_.setBaseWorldTransform(btTransform(btQuaternion(q.x(), q.y(), q.z(), q.w()), bt(base_position)));
    mb_.setBaseVel(btVector3(0, 0, 0));
    mb_.setBaseOmega(btVector3(0, 0, 0));
    state_.update(mb_);
    // Lift: the lowest ellipsoid point goes to floor_z + lift. A fixed base
    // stays where the case puts the body frame: its origin at floor_z + lift.
    const double lowest = lowest_point_z(body_, state_);
    if (fixed_base) base_position.z() += initial_.floor_z_m + initial_.lift_m;
    else if (std::isfinite(lowest)) base_position.z() += initial_.floor_z_m + initial_.lift_m - lowest;
    mb_.setBaseWorldTransform(btTransform(btQuaternion(q.x(), q.y(), q.z(), q.w()), bt(base_position)));
    state_.update(mb_);
    // Whole-body motion: a rigid motion about the whole-body COM.
    const Vec3 com = state_.center_of_mass();
    const Vec3& w = initial_.angular_velocity_rad_s;
    mb_.setBaseVel(bt(initial_.linear_velocity_m_s + w.cross(base_position - com)));
    mb_.setBaseOmega(bt(w));
    btAlignedObjectArray<btQuaternion> w2l;
    btAlignedObjectArray<btVector3> origins;
    mb_.updateCollisionObjectWorldTransforms(w2l, origins);
    state_.update(mb_);
    // The articulated-body quantities that calcAccelerationDeltasMultiDof
    // reads are computed by a zero-length dynamics pass.
    mb_.computeAccelerationsArticulatedBodyAlgorithmMultiDof(0.0, scratch_r_, scratch_v_, scratch_m_, false, false,
                                                             false);
    state_.update(mb_);
}

void Trial::refresh_inverse_inertia() {
    world_.refresh_articulated_caches();
    const int n = 6 + mb_.getNumDofs();
    std::vector<btScalar> force(n, 0.0), out(n, 0.0);
    for (int d = 0; d < n_dofs_; ++d) {
        const int slot = 6 + layout_.dof_link[d];
        force[slot] = 1.0;
        mb_.calcAccelerationDeltasMultiDof(force.data(), out.data(), scratch_r_, scratch_v_);
        inverse_inertia_[d] = std::max(0.0, static_cast<double>(out[slot]));
        for (int e = 0; e < n_dofs_; ++e) joint_inverse_inertia_(e, d) = out[6 + layout_.dof_link[e]];
        force[slot] = 0.0;
    }
    steps_since_refresh_ = 0;
}

// (M^-1)_dd, the DOF's free-floating inverse inertia, for the formula. With
// the dense M (options_.dense_inverse_mass) it is computed on demand: most
// DOFs are solver rows and never need it, and the factorisation is done
// at most once per (sub)step. The solve gives the DOF's whole column of the
// joint block too, which is what the coupled solve of the stops reads.
double Trial::inverse_inertia(int d) {
    if (!dense_ || inverse_known_[d]) return inverse_inertia_[d];
    if (!mass_factored_) {
        mass_factored_ = mass_factor_.compute(mass_.active(), mass_.active_parents());
        if (!mass_factored_) {
            // Not positive definite (cannot happen for a valid body): Bullet's solves.
            dense_ = false;
            refresh_inverse_inertia();
            return inverse_inertia_[d];
        }
    }
    const int first = mass_.first_active();
    const int slot = 6 + mb_.getLink(layout_.dof_link[d]).m_dofOffset - first;
    column_.assign(mass_factor_.size(), 0.0);
    column_[slot] = 1.0;
    mass_factor_.half_solve_path(column_.data(), slot);  // a unit column: zero off the DOF's path to the root
    mass_factor_.complete_solve(column_.data());
    for (int e = 0; e < n_dofs_; ++e) {
        const double value = column_[6 + mb_.getLink(layout_.dof_link[e]).m_dofOffset - first];
        joint_inverse_inertia_(e, d) = value;
        joint_inverse_inertia_(d, e) = value;
    }
    inverse_inertia_[d] = std::max(0.0, joint_inverse_inertia_(d, d));
    inverse_known_[d] = 1;
    return inverse_inertia_[d];
}

// The unconstrained velocity step from this (sub)step's M (built and, for
// the formula, mostly factored already) where nothing of Bullet's needs its
// articulated-body pass every step: the joint rows eliminated with the
// contact rows built directly, no joint-limit backstop rows, no RK4.
bool Trial::engine_velocity_step_allowed() {
    const EngineConstants& c = options_.constants;
    return c.engine_velocity_step && options_.dense_inverse_mass && world_.joint_rows() && c.eliminate_joint_rows &&
           c.direct_contact_rows && !(settings_.joint_limits && c.joint_limit_backstop) && !c.use_rk4;
}

// The Coriolis, centrifugal and gyroscopic terms of a midpoint step are
// taken at u + ½ h du/dt, du/dt from the last (sub)step's velocity change
// (contacts and stops included): at the start velocity they left the step
// first order in flight (docs/engine.md §11). Only the velocity step reads
// the prediction; the solve starts from u itself.
void Trial::predict_midpoint_velocity(double h) {
    const int n = 6 + n_dofs_;
    const btScalar* u = mb_.getVelocityVector();
    midpoint_velocity_.clear();
    if (static_cast<int>(previous_velocity_.size()) == n && previous_step_s_ > 0.0) {
        const double share = 0.5 * h / previous_step_s_;
        midpoint_velocity_.resize(n);
        for (int k = 0; k < n; ++k) midpoint_velocity_[k] = u[k] + share * (u[k] - previous_velocity_[k]);
    }
    previous_velocity_.assign(u, u + n);
    previous_step_s_ = h;
}

// u += h M^-1 (Q - C) at the state Bullet's step starts from (positions as
// in do_step, which built M; forces as accumulated). False: M could not be
// factored, Bullet takes the step.
bool Trial::velocity_step(double h) {
    if (!dense_) return false;
    if (!mass_factored_) mass_factored_ = mass_factor_.compute(mass_.active(), mass_.active_parents());
    if (!mass_factored_) return false;
    if (midpoint_velocity_.empty()) {
        bias_.compute(mb_, mass_, world_.world().getGravity(), bias_rhs_);
    } else {
        // The velocity terms at the step's middle (do_step's prediction);
        // the solve below still starts from the velocity at the step's start.
        btScalar* u = const_cast<btScalar*>(mb_.getVelocityVector());  // Bullet's own buffer, 6 + DOFs
        std::swap_ranges(midpoint_velocity_.begin(), midpoint_velocity_.end(), u);
        bias_.compute(mb_, mass_, world_.world().getGravity(), bias_rhs_);
        std::swap_ranges(midpoint_velocity_.begin(), midpoint_velocity_.end(), u);
    }
    const int first = mass_.first_active();
    acceleration_.assign(bias_rhs_.size(), 0.0);
    for (int k = first; k < bias_rhs_.size(); ++k) acceleration_[k] = bias_rhs_[k];
    mass_factor_.solve(acceleration_.data() + first);
    mb_.applyDeltaVeeMultiDof(acceleration_.data(), h);
    return true;
}

void Trial::update_elastic() {
    const std::vector<double>& q = state_.q();
    for (int d = 0; d < n_dofs_; ++d) elastic_[d] = laws_.curve(d, q);
}

double Trial::spring_energy_at_start() const {
    double e = 0.0;
    for (int d = 0; d < n_dofs_; ++d) e += laws_.energy_from_zero(d, state_.q());
    return e + drives_.spring_energy(state_.q());
}

// Would a segment hit a surface within the next base step at a speed that
// needs resolving? Deterministic: a function of the state only.
bool Trial::impact_ahead(double h) const {
    // A hard stop entered (or held) at speed: the stop is stiff.
    if (settings_.joint_limits) {
        for (int d = 0; d < n_dofs_; ++d) {
            const double q = state_.q()[d], qdot = state_.qdot()[d];
            if (std::abs(qdot) > options_.stop_rate_rad_s &&
                (laws_.beyond_range(d, q) || laws_.beyond_range(d, q + 1.5 * h * qdot)))
                return true;
        }
    }
    if (!settings_.contacts) return false;
    // Contacts still carrying an impact: the last step's largest contact
    // force above a few body weights.
    if (last_peak_contact_force_ > options_.impact_force_body_weights * body_weight_) return true;
    const double reach_time = 1.5 * h;
    const double skin = 0.005;
    // Two bounds skip most of the work without changing the answer (with a
    // margin for rounding): no point of the segment approaches anything
    // faster than |v| + |w| (bound + |offset|), and no surface is nearer to
    // the ellipsoid than to its bounding sphere.
    constexpr double margin = 1e-9;
    for (std::size_t s = 0; s < geometry_.size(); ++s) {
        const EllipsoidGeometry& g = geometry_[s];
        if (!g.present) continue;
        const Vec3 v = state_.segment_velocity(static_cast<int>(s));
        const Vec3 w = state_.segment_angular_velocity(static_cast<int>(s));
        const double fastest = (v.norm() + w.norm() * (g.bound + g.center_from_com.norm())) * (1.0 + margin) + margin;
        if (!(fastest > options_.impact_speed_m_s)) continue;
        const double reach = fastest * reach_time + skin + margin;
        const SegmentState pose = state_.segment_state(static_cast<int>(s));
        const Mat3 r_seg = pose.orientation.toRotationMatrix();
        const Mat3 r = r_seg * g.rotation;
        const Vec3 offset = r_seg * g.center_from_com;
        const Vec3 center = pose.com_m + offset;
        for (std::size_t i = 0; i < scene_.surfaces.size(); ++i) {
            const Surface& surface = scene_.surfaces[i];
            double gap = 0.0, approach = 0.0;
            if (surface.type == SurfaceType::plane) {
                const Vec3 n = surface.normal.normalized();
                if (n.dot(center - surface.center_m) - g.bound > reach) continue;
                const Vec3 local_n = r.transpose() * n;
                const Vec3 scaled = local_n.cwiseProduct(g.semi_axes);
                const double extent = scaled.norm();
                if (extent <= 0.0) continue;
                const Vec3 support = center - r * (scaled.cwiseProduct(g.semi_axes) / extent);
                gap = n.dot(center - surface.center_m) - extent;
                approach = -n.dot(v + w.cross(support - pose.com_m));
            } else {
                const Mat3& rb = surface_rotation_[i];
                const Vec3 p = rb.transpose() * (center - surface.center_m);
                const Vec3 half = 0.5 * surface.size_m;
                const Vec3 clamped = p.cwiseMax(-half).cwiseMin(half);
                const Vec3 outward = p - clamped;
                const double distance = outward.norm();
                if (distance - g.bound > reach) continue;
                if (distance > 1e-9) {
                    // Outside the box: the closest box point's outward
                    // direction stands in for the contact normal.
                    const Vec3 n = rb * (outward / distance);
                    const Vec3 local_n = r.transpose() * n;
                    const Vec3 scaled = local_n.cwiseProduct(g.semi_axes);
                    const double extent = scaled.norm();
                    const Vec3 support = center - r * (scaled.cwiseProduct(g.semi_axes) / extent);
                    gap = distance - g.bound;  // conservative: bounding sphere
                    approach = -n.dot(v + w.cross(support - pose.com_m));
                } else {
                    gap = -g.bound;
                    approach = v.norm() + w.norm() * (g.bound + offset.norm());
                }
            }
            if (approach > options_.impact_speed_m_s && gap < approach * reach_time + skin) return true;
        }
    }
    return false;
}

// A contact's rate: the undamped frequency sqrt(k/m) of the segment on it,
// or, overdamped, its slow decay rate w (zeta - sqrt(zeta^2 - 1)) (about k/c).
// Substeps of at most contact_rate_step / rate resolve it. By default the
// fixed impact_substeps are taken to resolve the default pair (2e5 N/m,
// 2e3 N s/m: at most 150 /s, 0.15 per substep of 1/960 s) and only a stiffer
// one, such as a dummy head's skin calibrated on a drop test (about
// 1000 /s), gets more (about 20, docs/effects.md). That leaves a foot dragged
// over the slab by a shove at h * rate 0.44 outside impacts, where the
// friction under it is what makes the fall depend on the step; the case's
// contact_resolution resolves every such contact (docs/engine.md,
// "Resolved contacts").
double contact_rate(const PairMaterial& p, double mass_kg) {
    const double w = std::sqrt(p.stiffness_N_per_m / mass_kg);
    const double zeta = p.damping_N_s_per_m / (2.0 * std::sqrt(p.stiffness_N_per_m * mass_kg));
    return zeta <= 1.0 ? w : w * (zeta - std::sqrt(zeta * zeta - 1.0));
}

void Trial::find_stiff_contacts() {
    // The case's contact_resolution, when set, applies to every contact that
    // needs more than one step; the default rule only to those that need more
    // than the fixed impact substeps.
    const bool resolve_all = settings_.contact_resolution > 0.0;
    contact_rate_step_ = resolve_all ? settings_.contact_resolution : options_.contact_rate_step;
    const double substeps_needed_beyond = resolve_all ? 1.0 : static_cast<double>(options_.impact_substeps);
    if (!settings_.contacts || !options_.adaptive_substeps || !(contact_rate_step_ > 0.0)) return;
    const double h = settings_.step_s;
    for (std::size_t s = 0; s < body_.segments.size(); ++s) {
        const double m = body_.segments[s].mass_kg;
        if (!geometry_[s].present || !(m > 0.0)) continue;
        double rate = 0.0;
        for (std::size_t i = 0; i < scene_.surfaces.size(); ++i) {
            const PairMaterial p = world_.material({true, static_cast<int>(s)}, {false, static_cast<int>(i)});
            if (p.stiffness_N_per_m > 0.0) rate = std::max(rate, contact_rate(p, m));
        }
        // A limb on the torso is a contact too (its law is the segments'
        // tissues in series): resolved like a surface when the case asks.
        if (resolve_all && settings_.self_collision) {
            self_partners_.resize(body_.segments.size());
            sphere_motion_.resize(body_.segments.size());
            const auto& excluded = world_.excluded_segment_pairs();
            for (std::size_t t = 0; t < body_.segments.size(); ++t) {
                if (t == s || !geometry_[t].present) continue;
                const std::pair<int, int> key(static_cast<int>(std::min(s, t)), static_cast<int>(std::max(s, t)));
                if (std::find(excluded.begin(), excluded.end(), key) != excluded.end()) continue;
                const PairMaterial p = world_.material({true, static_cast<int>(s)}, {true, static_cast<int>(t)});
                if (!(p.stiffness_N_per_m > 0.0)) continue;
                self_partners_[s].push_back(static_cast<int>(t));
                rate = std::max(rate, contact_rate(p, m));
            }
        }
        if (h * rate / contact_rate_step_ > substeps_needed_beyond)
            stiff_contacts_.emplace_back(static_cast<int>(s), rate);
    }
}

// The rate of the stiffest such contact that is loaded (more than one body
// weight in the last step) or may be reached within 1.5 base steps
// (bounding sphere); 0 when none.
Trial::SphereMotion Trial::bounding_sphere_motion(int s) const {
    const EllipsoidGeometry& g = geometry_[s];
    const SegmentState pose = state_.segment_state(s);
    const Vec3 offset = pose.orientation.toRotationMatrix() * g.center_from_com;
    return {pose.com_m + offset,
            state_.segment_velocity(s).norm() + state_.segment_angular_velocity(s).norm() * (g.bound + offset.norm())};
}

double Trial::stiff_contact_rate(double h) const {
    // Segment pairs read every partner's motion: taken once per call.
    if (!self_partners_.empty())
        for (std::size_t s = 0; s < self_partners_.size(); ++s)
            if (geometry_[s].present) sphere_motion_[s] = bounding_sphere_motion(static_cast<int>(s));
    double rate = 0.0;
    for (const auto& [s, r] : stiff_contacts_) {
        if (r <= rate) continue;
        if (contacts_.last_force_on(s) > body_weight_) {
            rate = r;
            continue;
        }
        const EllipsoidGeometry& g = geometry_[s];
        const SphereMotion motion = self_partners_.empty() ? bounding_sphere_motion(s) : sphere_motion_[s];
        const Vec3& center = motion.center;
        const double speed = motion.speed;
        for (std::size_t i = 0; i < scene_.surfaces.size(); ++i) {
            const Surface& surface = scene_.surfaces[i];
            double distance = 0.0;
            if (surface.type == SurfaceType::plane) {
                distance = surface.normal.normalized().dot(center - surface.center_m);
            } else {
                const Vec3 p = surface_rotation_[i].transpose() * (center - surface.center_m);
                const Vec3 half = 0.5 * surface.size_m;
                distance = (p - p.cwiseMax(-half).cwiseMin(half)).norm();
            }
            if (distance - g.bound < speed * 1.5 * h + 0.005) rate = r;
        }
        if (rate == r || self_partners_.empty()) continue;
        for (const int t : self_partners_[s]) {
            const SphereMotion& other = sphere_motion_[t];
            const double gap = (center - other.center).norm() - g.bound - geometry_[t].bound;
            if (gap < (speed + other.speed) * 1.5 * h + 0.005) {
                rate = r;
                break;
            }
        }
    }
    return rate;
}

bool Trial::state_is_finite() const {
    const btVector3 p = mb_.getBasePos(), v = mb_.getBaseVel(), w = mb_.getBaseOmega();
    for (int i = 0; i < 3; ++i)
        if (!std::isfinite(p[i]) || !std::isfinite(v[i]) || !std::isfinite(w[i])) return false;
    for (int d = 0; d < n_dofs_; ++d)
        if (!std::isfinite(state_.q()[d]) || !std::isfinite(state_.qdot()[d])) return false;
    return true;
}

double Trial::effective_inverse_mass(int segment, const Vec3& direction) {
    world_.refresh_articulated_caches();  // Bullet's solve below reads them
    const int n = 6 + mb_.getNumDofs();
    std::vector<btScalar> jac(n, 0.0), dv(n, 0.0);
    const btVector3 point = state_.link_position(state_.segment_index(segment));
    mb_.fillContactJacobianMultiDof(segment_link(segment), point, bt(direction), jac.data(), scratch_r_, scratch_v_,
                                    scratch_m_);
    mb_.calcAccelerationDeltasMultiDof(jac.data(), dv.data(), scratch_r_, scratch_v_);
    double w = 0.0;
    for (int i = 0; i < n; ++i) w += jac[i] * dv[i];
    return w;
}

// An instantaneous impulse at the segment's COM: exact velocity change of
// the whole articulated body, dq = M^-1 J^T impulse.
void Trial::apply_point_impulse(int segment, const Vec3& direction, double impulse) {
    world_.refresh_articulated_caches();
    const int n = 6 + mb_.getNumDofs();
    std::vector<btScalar> jac(n, 0.0), dv(n, 0.0);
    const btVector3 point = state_.link_position(state_.segment_index(segment));
    mb_.fillContactJacobianMultiDof(segment_link(segment), point, bt(direction), jac.data(), scratch_r_, scratch_v_,
                                    scratch_m_);
    mb_.calcAccelerationDeltasMultiDof(jac.data(), dv.data(), scratch_r_, scratch_v_);
    mb_.applyDeltaVeeMultiDof(dv.data(), impulse);
}

void Trial::apply_instant_push(std::size_t i) {
    const Push& push = pushes_[i];
    const Vec3 d = push.direction.normalized();
    const int segment = body_.segment_index(push.segment);
    const double before = state_.kinetic_energy();
    previous_velocity_.clear();  // the jump is no part of the motion's rate of change
    if (push.kind == PushKind::velocity_change && push.whole_body) {
        mb_.setBaseVel(mb_.getBaseVel() + bt(push.speed_m_s * d));
    } else if (push.kind == PushKind::velocity_change) {
        const double w = effective_inverse_mass(segment, d);
        if (w > 0.0) apply_point_impulse(segment, d, push.speed_m_s / w);
    } else {
        apply_point_impulse(segment, d, push.impulse_N_s);
    }
    state_.update(mb_);
    input_ += state_.kinetic_energy() - before;
    push_done_[i] = true;
    // An instantaneous push is an idealised velocity jump, not a head
    // impact: it is kept out of the head acceleration.
    if (head_ >= 0) head_velocity_ = state_.segment_velocity(head_);
}

void Trial::do_step(double h) {
    if (midpoint_) {
        // The step's first half: positions drift with the velocity at its
        // start; forces, contacts and the solve are taken at the midpoint.
        q_before_ = state_.q();
        elastic_before_ = elastic_;
        predict_midpoint_velocity(h);
        world_.drift(0.5 * h);
        state_.update(mb_, world_.link_chain());
    }
    // M^-1 serves the DOFs outside the solver rows (the hard stops) and the drives.
    ImplicitJointRows* rows = world_.joint_rows();
    // A prescribed motion's row is as stiff as a hard stop and couples whole
    // chains: the solver gets more iterations while one acts (measured on a
    // backward fall started by the ankles: 20 blew up; 100, 150, 300 and
    // 1000 gave head forces within 0.05 %).
    const bool tracking = !drives_.empty() && drives_.tracking_any(t_, h);
    world_.world().getSolverInfo().m_numIterations =
        tracking ? std::max(settings_.solver_iterations, options_.tracking_solver_iterations) : settings_.solver_iterations;
    // M at this (sub)step's configuration serves both the formula's
    // (M^-1)_ii and the solver's elimination of the joint rows (the solve
    // runs at the same joint angles; only velocities change before it).
    dense_ = options_.dense_inverse_mass;
    mass_factored_ = false;
    if (dense_) {
        mass_.update(mb_);
        inverse_known_.assign(n_dofs_, 0);
    }
    if (rows) rows->share_mass(dense_ ? &mass_ : nullptr);
    if (!dense_ && (!rows || !drives_.empty() || !options_.stops_in_solver_rows)) {
        if (steps_since_refresh_ >= options_.inverse_inertia_refresh_steps || tracking) refresh_inverse_inertia();
        ++steps_since_refresh_;
    }
    // The law is linearised at the predicted angle q + theta h qdot (for a
    // linear law this is exactly the semi-implicit formula; for a hard stop
    // it engages in the step that would cross the limit, not one step late).
    const std::vector<double>& q = state_.q();
    const std::vector<double>& qdot = state_.qdot();
    // The hard stops as one-sided rows need the rows eliminated (the
    // default); while a prescribed motion tracks, every DOF is a row anyway.
    const bool stop_rows = (settings_.stop_rows || settings_.rigid_stops) && rows && rows->eliminated() && !tracking;
    if (rows) rows->clear_stops();
    for (int d = 0; d < n_dofs_; ++d) {
        const bool stop = settings_.joint_limits &&
                          (laws_.beyond_range(d, q[d]) || laws_.beyond_range(d, q[d] + h * qdot[d]));
        stop_predicted_[d] = stop;
        // A stop row takes the stop; the curve keeps its trapezoidal step,
        // or, in a midpoint step, is taken at the midpoint itself (where
        // the drift has put q): θ > 0 would move the force off the middle
        // (measured worse, docs/engine.md §11). It is then explicit in its
        // stiffness, stable while h sqrt(k / I) < 2 for the stiffest curve.
        theta_[d] = stop && !stop_rows ? 1.0 : (midpoint_ ? 0.0 : options_.spring_theta);
        q_lin_[d] = q[d] + theta_[d] * h * qdot[d];
    }
    // Diagonal semi-implicit torque for the DOFs inside their range. The
    // DOFs in a hard stop are solved together with the full joint block of
    // M^-1: two stops linked through a light segment (the neck between its
    // two ball joints) each yield if treated alone (docs/engine.md).
    coupled_.clear();
    for (int d = 0; d < n_dofs_; ++d) {
        const LawSample law = laws_.elastic(d, q_lin_);
        const double c = laws_.damping(d);
        rhs_[d] = law.torque_Nm - c * qdot[d];
        implicit_gain_[d] = c + theta_[d] * h * std::max(0.0, law.stiffness_Nm_per_rad);
        if (theta_[d] == 1.0 && settings_.joint_limits && laws_.beyond_range(d, q_lin_[d])) coupled_.push_back(d);
    }
    if (!drives_.empty()) add_drive_torques(h);
    if (rows && tracking) {
        // While a prescribed motion acts (the first instants of a trial)
        // every DOF is a solver row, hard stops included, solved with the
        // contacts: a driven ankle must move the body standing on it, which
        // the free-floating M^-1 of the formula cannot see (measured: 3 of
        // 15 deg reached, step-dependent). A driven DOF's row relaxes toward
        // the reference rate, so that its explicit part is k times the
        // tracking error rather than G qdot: thousands of N m whose velocity
        // increment Bullet's coordinate-velocity cap clipped before the
        // solve (measured: an elbow driven in free flight blew up).
        for (int d = 0; d < n_dofs_; ++d) {
            const double v0 = drives_.reference_rate(d, t_, h);
            torque_[d] = rhs_[d] + implicit_gain_[d] * (qdot[d] - v0);
            rows->set_row(d, implicit_gain_[d], v0);
            in_row_[d] = 1;
        }
        coupled_.clear();
    } else if (rows) {
        // tau = rhs - G (qdot_new - qdot) = (rhs + G qdot) - G qdot_new: the
        // first part is applied as a torque, the solver adds -G qdot_new
        // together with the contacts. Split this way the explicit part stays
        // of the size of the law at the current angle (for a linear law it is
        // exactly -k q): a stop's large tau(q_lin) and its G qdot cancel here
        // instead of inside the iterative solve.
        // A DOF in its hard stop keeps the formula and the coupled solve
        // below unless stops_in_solver_rows: as a row its gain h k_stop is so
        // stiff that the iterative solve, coupled through the light neck,
        // does not converge at violent impacts and injects energy (measured,
        // docs/engine.md).
        std::vector<int> stops;
        for (int d = 0; d < n_dofs_; ++d) {
            const bool in_stop = theta_[d] == 1.0 && settings_.joint_limits && laws_.beyond_range(d, q_lin_[d]);
            if (stop_rows && stop_predicted_[d]) {
                add_stop_row(d, h);
                continue;
            }
            // Rows carry damping; an undamped DOF (damping off, or c = 0)
            // keeps the formula, whose trapezoidal spring conserves energy
            // better than an iteratively solved row (android tumbling in the
            // air: 0.58 % drift with rows against < 0.5 % without).
            const bool undamped = !(laws_.damping(d) > 0.0) && !drives_.has_spring(d) && !drives_.has_active(d);
            // A stiff Kelvin-Voigt spring (a locked joint, effects) is a stop too.
            // With the stops as rows, a stiff spring is an eliminated row
            // too (solved exactly, so its stiffness needs no iterations).
            const bool stiff = in_stop || (stiff_spring_[d] && !stop_rows);
            if ((stiff && !options_.stops_in_solver_rows) || undamped) {
                rows->set_row(d, 0.0, 0.0);
                in_row_[d] = 0;
                if (stiff) stops.push_back(d);
                continue;
            }
            torque_[d] = rhs_[d] + implicit_gain_[d] * qdot[d];
            rows->set_row(d, implicit_gain_[d], 0.0);
            in_row_[d] = 1;
        }
        coupled_ = stops;
    }
    // The formula for every DOF outside the solver rows: (tau - c qdot) /
    // (1 + h m G), m its free-floating inverse inertia.
    for (int d = 0; d < n_dofs_; ++d)
        if (!in_row_[d]) torque_[d] = rhs_[d] / (1.0 + h * inverse_inertia(d) * implicit_gain_[d]);
    if (coupled_.size() > 1) {
        for (const int d : coupled_) inverse_inertia(d);  // their columns of the joint block
        const int m = static_cast<int>(coupled_.size());
        Eigen::MatrixXd system = Eigen::MatrixXd::Identity(m, m);
        Eigen::VectorXd right(m);
        for (int a = 0; a < m; ++a) {
            const int i = coupled_[a];
            double from_others = 0.0;
            for (int j = 0; j < n_dofs_; ++j)
                if (std::find(coupled_.begin(), coupled_.end(), j) == coupled_.end())
                    from_others += joint_inverse_inertia_(i, j) * torque_[j];
            right(a) = rhs_[i] - h * implicit_gain_[i] * from_others;
            for (int b = 0; b < m; ++b)
                system(a, b) += h * implicit_gain_[i] * joint_inverse_inertia_(i, coupled_[b]);
        }
        const Eigen::VectorXd solved = system.partialPivLu().solve(right);
        for (int a = 0; a < m; ++a) torque_[coupled_[a]] = solved(a);
    }
    for (int d = 0; d < n_dofs_; ++d) mb_.addJointTorque(layout_.dof_link[d], torque_[d]);
    // A push spread over a duration: constant force J/duration on the
    // segment's COM for the part of this step inside the push window.
    spread_.clear();
    for (const Push& push : pushes_) {
        if (push.kind != PushKind::impulse || !(push.duration_s > 0.0)) continue;
        const double overlap = std::min(t_ + h, push.time_s + push.duration_s) - std::max(t_, push.time_s);
        if (overlap > 0.0) {
            SpreadPush& p = spread_.emplace_back();
            p.segment = body_.segment_index(push.segment);
            p.force = push.direction.normalized() * (push.impulse_N_s / push.duration_s) * (overlap / h);
            p.v_before = state_.segment_velocity(p.segment);
            if (segment_link(p.segment) < 0)
                mb_.addBaseForce(bt(p.force));
            else
                mb_.addLinkForce(segment_link(p.segment), bt(p.force));
        }
    }

    if (!midpoint_) {
        q_before_ = state_.q();
        elastic_before_ = elastic_;
    }
    for (std::size_t s = 0; s < motion_.size(); ++s) {
        const int i = static_cast<int>(s);
        const int index = state_.segment_index(i);
        const btVector3 com = state_.link_position(index);
        motion_[s] = {Vec3(com.x(), com.y(), com.z()), state_.segment_velocity(i), state_.segment_angular_velocity(i)};
    }
    world_.set_segment_motion(motion_);
    world_.step(h);
    t_ += h;
    ++steps_;
    state_.update(mb_, world_.link_chain());
    update_elastic();
    for (int d = 0; d < n_dofs_; ++d)
        spring_ += laws_.energy_increment(d, q_before_, state_.q(), elastic_before_[d].torque_Nm, elastic_[d].torque_Nm);
    for (const SpreadPush& p : spread_)
        input_ += p.force.dot(0.5 * (p.v_before + state_.segment_velocity(p.segment))) * h;
    if (!drives_.empty()) {
        spring_ += drives_.spring_energy(state_.q()) - drives_.spring_energy(q_before_);
        // The drives' work. Their torque is what the DOF got beyond its
        // passive law's implicit torque at the actual end velocity (the
        // energy account treats that part as spring and dissipation). In a
        // solver row the DOF got rhs - G (qdot_new - qdot), so the drives'
        // share is exactly their own implicit term; with the formula it got torque_.
        for (int d = 0; d < n_dofs_; ++d) {
            if (!drives_.has_active(d)) continue;
            const double dv = state_.qdot()[d] - drive_qdot_start_[d];
            const double passive = (rhs_[d] - drive_rhs_[d]) - (implicit_gain_[d] - drive_gain_[d]) * dv;
            const double tau = in_row_[d] ? drive_rhs_[d] - drive_gain_[d] * dv : torque_[d] - passive;
            // Mean rate over the step, as for a spread push: for a torque
            // alone this is the exact kinetic-energy change (tau dq with
            // Bullet's dq = h qdot_new overcounts by a step's share).
            input_ += tau * 0.5 * (drive_qdot_start_[d] + state_.qdot()[d]) * h;
        }
    }

    contacts_.record(*world_.world().getDispatcher(), t_, h);
    for (std::size_t s = 0; s < body_.segments.size(); ++s)
        step_peak_contact_force_ = std::max(step_peak_contact_force_, contacts_.last_force_on(static_cast<int>(s)));
    if (head_ >= 0) {
        const Vec3 v = state_.segment_velocity(head_);
        const Vec3 proper = (v - head_velocity_) / h - gravity_;
        head_velocity_ = v;
        head_t_.push_back(t_);
        head_a_g_.push_back(proper.norm() / kStandardGravity);
        head_peak_ = std::max(head_peak_, contacts_.last_force_on(head_));
    }
}

// A DOF in its hard stop with SimulationSettings::stop_rows: its curve and
// damping stay the DOF's joint row (or its formula when undamped), and the
// stop's excess over the curve becomes a one-sided row of the contacts'
// solve (ImplicitJointRows::StopRow), which sees the mobility the body
// actually has.
void Trial::add_stop_row(int d, double h) {
    ImplicitJointRows* rows = world_.joint_rows();
    const std::vector<double>& q = state_.q();
    const std::vector<double>& qdot = state_.qdot();
    // The stop's share of the law at q_lin leaves the DOF's own terms.
    const LawSample law = laws_.elastic(d, q_lin_);
    const LawSample curve = laws_.curve(d, q_lin_);
    rhs_[d] -= law.torque_Nm - curve.torque_Nm;
    implicit_gain_[d] -= theta_[d] * h * (std::max(0.0, law.stiffness_Nm_per_rad) - std::max(0.0, curve.stiffness_Nm_per_rad));
    const bool undamped = !(laws_.damping(d) > 0.0) && !drives_.has_spring(d) && !drives_.has_active(d);
    if (undamped || !(implicit_gain_[d] > 0.0)) {
        rows->set_row(d, 0.0, 0.0);
        in_row_[d] = 0;
    } else {
        torque_[d] = rhs_[d] + implicit_gain_[d] * qdot[d];
        rows->set_row(d, implicit_gain_[d], 0.0);
        in_row_[d] = 1;
    }
    // The stop's spring linearised at the penetration predicted for the end
    // of the step, d_p = d + h max(0, rate in): the stop stiffens
    // exponentially (1000 times within 2 degrees, docs/passive-laws.md), and
    // its tangent at the current penetration would let the DOF sink far past
    // the point where the law stops it. Its tangent at d_p, taken at d, is
    // the row's torque (negative while the DOF is short of where the tangent
    // starts to push, which makes the row speculative).
    const DofRange& range = laws_.dof(d).range;
    ImplicitJointRows::StopRow stop;
    stop.dof = d;
    const bool upper = q[d] > range.upper_rad || q[d] + h * qdot[d] > range.upper_rad;
    stop.sign = upper ? -1.0 : 1.0;
    const double limit = upper ? range.upper_rad : range.lower_rad;
    const double penetration = -stop.sign * (q[d] - limit);
    stop.penetration_rad = penetration;
    largest_stop_penetration_ = std::max(largest_stop_penetration_, penetration);
    if (settings_.rigid_stops) {
        stop.rigid_relaxation_s = options_.rigid_stop_relaxation_s;
        rows->add_stop(stop);
        return;
    }
    const double predicted = penetration + h * std::max(0.0, -stop.sign * qdot[d]);
    stop_probe_ = q;
    stop_probe_[d] = limit - stop.sign * std::max(predicted, 1e-9);
    const LawSample full = laws_.elastic(d, stop_probe_);
    const LawSample own = laws_.curve(d, stop_probe_);
    stop.stiffness_Nm_per_rad = std::max(0.0, full.stiffness_Nm_per_rad - own.stiffness_Nm_per_rad);
    stop.torque_Nm = stop.sign * (full.torque_Nm - own.torque_Nm) + stop.stiffness_Nm_per_rad * (penetration - predicted);
    rows->add_stop(stop);
}

// The joint drives' terms (docs/effects.md), added to the passive laws'
// semi-implicit torque: Kelvin-Voigt springs as part of the law, motions and
// torque pulses on top of it (their share is recorded for the work account).
void Trial::add_drive_torques(double h) {
    drives_.begin_step(t_, h, state_.q());
    const std::vector<double>& q = state_.q();
    const std::vector<double>& qdot = state_.qdot();
    for (int d = 0; d < n_dofs_; ++d) {
        const bool spring = drives_.has_spring(d), active = drives_.has_active(d);
        if (!spring && !active) continue;
        const double m = inverse_inertia(d);
        if (spring) {
            const DriveTerm s = drives_.springs(d, q[d], qdot[d], h, theta_[d]);
            rhs_[d] += s.rhs;
            implicit_gain_[d] += s.gain;
            // Stiffer than the DOF's own response within a step (h m G > 1):
            // as a solver row it did not converge (a hip locked at
            // 10,000 N m/deg blew up at 20 iterations; at 100 N m/deg it did not).
            stiff_spring_[d] = h * m * s.gain > 1.0;
        }
        if (!active) continue;
        const DriveTerm a = drives_.active(d, t_, h, q[d], qdot[d]);
        drive_rhs_[d] = a.rhs;
        drive_gain_[d] = a.gain;
        drive_qdot_start_[d] = qdot[d];
        rhs_[d] += a.rhs;
        implicit_gain_[d] += a.gain;
    }
    // While a DOF tracks a motion, every DOF is solved together with the full
    // joint block of M^-1 (fresh): a stiff DOF drives its neighbours, whose
    // own torques would not see it (holding lower_neck alone blew up).
    if (drives_.tracking_any(t_, h)) {
        coupled_.clear();
        for (int d = 0; d < n_dofs_; ++d) coupled_.push_back(d);
    }
}

void Trial::sample(double t) {
    TrajectorySample s;
    s.t_s = t;
    s.segments.reserve(body_.segments.size());
    for (std::size_t i = 0; i < body_.segments.size(); ++i) s.segments.push_back(state_.segment_state(static_cast<int>(i)));
    s.contact_force_N.reserve(body_.segments.size());
    for (std::size_t i = 0; i < body_.segments.size(); ++i)
        s.contact_force_N.push_back(contacts_.last_force_on(static_cast<int>(i)));
    s.kinetic_J = state_.kinetic_energy();
    s.potential_J = state_.potential_energy(gravity_);
    s.spring_J = spring_;
    s.input_J = input_;
    s.dissipated_J = input_ + initial_energy_ - (s.kinetic_J + s.potential_J + s.spring_J);
    trajectory_.push_back(std::move(s));
}

SimulationResult Trial::run() {
    SimulationResult result;
    set_initial_state();
    if (engine_velocity_step_allowed()) world_.set_velocity_step([this](double h) { return velocity_step(h); });
    update_elastic();
    spring_ = spring_energy_at_start();
    initial_energy_ = mechanical_energy();
    refresh_inverse_inertia();
    if (head_ >= 0) head_velocity_ = state_.segment_velocity(head_);

    for (std::size_t i = 0; i < pushes_.size(); ++i)
        if (instant_push(i) && pushes_[i].time_s <= 0.0) apply_instant_push(i);

    const double h = settings_.step_s;
    const double sample_dt = 1.0 / settings_.sample_rate_hz;
    double next_sample = 0.0;
    sample(0.0);
    next_sample += sample_dt;
    double rest_since = -1.0;
    result.status = TrialStatus::time_limit;
    result.status_reason = "time limit";
    while (t_ < settings_.max_time_s - 1e-12) {
        for (std::size_t i = 0; i < pushes_.size(); ++i)
            if (instant_push(i) && !push_done_[i] && t_ >= pushes_[i].time_s - 1e-12) apply_instant_push(i);
        const bool substep = options_.adaptive_substeps && options_.impact_substeps > 1 && impact_ahead(h);
        int n = substep ? options_.impact_substeps : 1;
        if (!stiff_contacts_.empty())
            if (const double rate = stiff_contact_rate(h); rate > 0.0)
                n = std::max(n, static_cast<int>(std::ceil(h * rate / contact_rate_step_)));
        if (n > 1) ++substeps_taken_;
        step_peak_contact_force_ = 0.0;
        for (int k = 0; k < n; ++k) do_step(h / n);
        last_peak_contact_force_ = step_peak_contact_force_;

        if (!state_is_finite() || !std::isfinite(state_.kinetic_energy())) {
            result.status = TrialStatus::unstable;
            result.status_reason = "NaN or infinite state at t = " + format_number(t_) + " s";
            break;
        }
        if (world_.stop_rows_unsolved() > 0) {
            result.status = TrialStatus::unstable;
            result.status_reason = "the hard stops' rows could not be solved (a contact the row-space solve does not cover) at t = " +
                                   format_number(t_) + " s";
            break;
        }
        if (world_.joint_rows_unsolved() > 0) {
            result.status = TrialStatus::unstable;
            result.status_reason = "the joint laws' implicit terms could not be solved (mass matrix not positive definite) at t = " +
                                   format_number(t_) + " s";
            break;
        }
        const double growth = mechanical_energy() - initial_energy_ - input_;
        if (growth > settings_.energy_growth_tolerance_J) {
            result.status = TrialStatus::unstable;
            result.status_reason = "energy grew by " + format_number(growth) + " J at t = " + format_number(t_) + " s";
            break;
        }
        if (t_ >= next_sample - 1e-12) {
            sample(t_);
            while (next_sample <= t_ + 1e-12) next_sample += sample_dt;
        }
        bool push_pending = drives_.pending(t_);
        for (const Push& p : pushes_) push_pending = push_pending || t_ < p.time_s + p.duration_s;
        if (state_.kinetic_energy() < settings_.rest.kinetic_energy_J && !push_pending) {
            if (rest_since < 0.0) rest_since = t_;
            if (t_ - rest_since >= settings_.rest.hold_s - 1e-12 && t_ >= settings_.rest.min_time_s - 1e-12) {
                result.status = TrialStatus::ok;
                result.status_reason = "at rest";
                break;
            }
        } else {
            rest_since = -1.0;
        }
    }
    if (trajectory_.empty() || trajectory_.back().t_s < t_) sample(t_);

    result.end_time_s = t_;
    result.steps = steps_;
    for (const Segment& s : body_.segments) result.segment_names.push_back(s.name);
    const bool finite = result.status != TrialStatus::unstable || state_is_finite();
    for (std::size_t s = 0; s < body_.segments.size(); ++s)
        result.final_segments.push_back(state_.segment_state(static_cast<int>(s)));
    for (std::size_t j = 0; j < body_.joints.size(); ++j) {
        std::vector<double> angles;
        for (int link : layout_.joint_links[j]) angles.push_back(mb_.getJointPos(link));
        result.final_joint_angles_rad[body_.joints[j].name] = angles;
    }
    result.trajectory = std::move(trajectory_);
    result.contacts = contacts_.events();
    result.head_peak_force_N = head_peak_;
    result.hic15 = finite ? head_injury_criterion(0.0, head_t_, head_a_g_, 0.015) : 0.0;
    world_.record_settings(result.settings, result.settings_text);
    result.settings["step_s"] = h;
    result.settings["solver_iterations"] = settings_.solver_iterations;
    result.settings["max_time_s"] = settings_.max_time_s;
    result.settings["sample_rate_hz"] = settings_.sample_rate_hz;
    result.settings["self_collision"] = settings_.self_collision;
    result.settings["joint_damping"] = settings_.joint_damping;
    result.settings["joint_limits"] = settings_.joint_limits;
    result.settings["passive_laws"] = settings_.passive_laws;
    result.settings["contacts"] = settings_.contacts;
    result.settings["contact_resolution"] = settings_.contact_resolution;
    result.settings["single_point_contacts"] = settings_.single_point_contacts;
    result.settings["stop_rows"] = settings_.stop_rows;
    result.settings["rigid_stops"] = settings_.rigid_stops;
    result.settings_text["integrator"] = integrator_name(settings_.integrator);
    result.settings["engine.rigid_stop_relaxation_s"] = options_.rigid_stop_relaxation_s;
    // How far past its limit any DOF with a stop row was at the start of a
    // (sub)step: the law lets a loaded DOF sink into its 2-degree ramp, a
    // rigid stop only by what an unconverged solve leaves.
    if (settings_.stop_rows || settings_.rigid_stops)
        result.settings["engine.stop_rows_largest_penetration_deg"] = largest_stop_penetration_ * kDegPerRad;
    result.settings["rest.kinetic_energy_J"] = settings_.rest.kinetic_energy_J;
    result.settings["rest.hold_s"] = settings_.rest.hold_s;
    result.settings["rest.min_time_s"] = settings_.rest.min_time_s;
    result.settings["energy_growth_tolerance_J"] = settings_.energy_growth_tolerance_J;
    result.settings["engine.adaptive_substeps"] = options_.adaptive_substeps;
    result.settings["engine.impact_substeps"] = options_.impact_substeps;
    result.settings["engine.impact_speed_m_s"] = options_.impact_speed_m_s;
    result.settings["engine.impact_force_body_weights"] = options_.impact_force_body_weights;
    result.settings["engine.stop_rate_rad_s"] = options_.stop_rate_rad_s;
    result.settings["engine.contact_rate_step"] = options_.contact_rate_step;
    result.settings["engine.effective_contact_rate_step"] = contact_rate_step_;
    result.settings["engine.stiff_contact_segments"] = static_cast<double>(stiff_contacts_.size());
    double self_pairs = 0.0;  // each pair counted once
    for (std::size_t s = 0; s < self_partners_.size(); ++s)
        for (const int t : self_partners_[s]) self_pairs += static_cast<int>(s) < t ? 1.0 : 0.0;
    result.settings["engine.self_contact_pairs"] = self_pairs;
    result.settings["engine.spring_theta"] = options_.spring_theta;
    result.settings["engine.inverse_inertia_refresh_steps"] = options_.inverse_inertia_refresh_steps;
    result.settings["engine.dense_inverse_mass"] = options_.dense_inverse_mass ? 1.0 : 0.0;
    result.settings["engine.substepped_base_steps"] = static_cast<double>(substeps_taken_);
    result.settings["energy.initial_J"] = initial_energy_;
    result.settings_text["engine.joint_torque"] =
        "semi-implicit per DOF: tau = (tau_law - (c + theta h k) qdot) / (1 + h m (c + theta h k)), "
        "m = (M^-1)_ii, theta = 1 beyond the range";
    result.settings_text["engine.hic"] =
        "HIC15 from |a - g| of the head COM (finite-differenced velocity per (sub)step), in g";
    return result;
}

}  // namespace

SimulationResult simulate(const BodyModel& body, const Scene& scene, const InitialConditions& initial,
                          const SimulationSettings& settings, const EngineOptions& options) {
    check_settings(settings);
    Trial trial(body, scene, initial, settings, options);
    return trial.run();
}

SimulationResult simulate(const BodyModel& body, const Scene& scene, const InitialConditions& initial,
                          const SimulationSettings& settings) {
    return simulate(body, scene, initial, settings, EngineOptions{});
}

}  // namespace fallrecon
