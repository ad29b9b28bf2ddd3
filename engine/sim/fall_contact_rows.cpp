// The body's contact rows built for the effective mass M~ = M + h G
// directly (sim/fall_constraint_solver.hpp), in place of Bullet's set-up
// (btMultiBodyConstraintSolver::convertMultiBodyContact) followed by the
// rewrite. Each row is what Bullet would build, field for field, except
// its velocity response (M~^-1 J^T instead of M^-1 J^T, without the
// articulated-body solve), its diagonal (J M~^-1 J^T + cfm) and its
// velocity error, taken after the joint terms' shift. What the rows hold,
// in Bullet's conventions:
//   normal row: impulse in [0, 1e10], rhs = (positional error + velocity
//     error) / diagonal, the positional error -distance erp / h for a
//     penetration, the velocity error restitution - J u (- distance / h
//     for a speculative contact, distance > 0);
//   two friction rows per point (btPlaneSpace1 directions), impulse in
//     [-mu, mu] times the normal one (Bullet's implicit friction cone).
// Compliance: the point's stiffness k and damping c give cfm = 1 / (h k + c)
// / h and erp = h k / (h k + c) (Bullet's contact stiffness and damping).

#include <algorithm>

#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include "sim/contact_jacobian.hpp"
#include "sim/fall_constraint_solver.hpp"

namespace fallrecon {

// Bullet's set-up is kept wherever these rows would not be its rows: a
// second moving body, a dynamic rigid body, rolling or spinning friction,
// anisotropic friction, cached friction directions or warm-started
// articulated rows (none of which a fall case uses).
bool FallConstraintSolver::can_build_rows(btPersistentManifold** manifolds, int count,
                                          const btContactSolverInfo& info) const {
    if (info.m_solverMode & (SOLVER_USE_ARTICULATED_WARMSTARTING | SOLVER_ENABLE_FRICTION_DIRECTION_CACHING)) return false;
    for (int i = 0; i < count; ++i) {
        const btPersistentManifold* manifold = manifolds[i];
        if (!btMultiBodyLinkCollider::upcast(manifold->getBody0()) && !btMultiBodyLinkCollider::upcast(manifold->getBody1()))
            return false;  // Bullet's rigid-body path
        for (const btCollisionObject* object : {manifold->getBody0(), manifold->getBody1()}) {
            if (const btMultiBodyLinkCollider* collider = btMultiBodyLinkCollider::upcast(object)) {
                if (collider->m_multiBody != body_) return false;
            } else if (btRigidBody::upcast(object) || !object->isStaticOrKinematicObject()) {
                return false;
            }
            if (object->hasAnisotropicFriction(btCollisionObject::CF_ANISOTROPIC_FRICTION |
                                               btCollisionObject::CF_ANISOTROPIC_ROLLING_FRICTION))
                return false;
        }
        for (int j = 0; j < manifold->getNumContacts(); ++j) {
            const btManifoldPoint& point = manifold->getContactPoint(j);
            if (point.m_combinedRollingFriction > 0 || point.m_combinedSpinningFriction > 0) return false;
        }
    }
    return true;
}

void FallConstraintSolver::build_contact_rows(btPersistentManifold* manifold, const btContactSolverInfo& info) {
    btCollisionObject* object0 = const_cast<btCollisionObject*>(manifold->getBody0());
    btCollisionObject* object1 = const_cast<btCollisionObject*>(manifold->getBody1());
    const btMultiBodyLinkCollider* collider[2] = {btMultiBodyLinkCollider::upcast(object0),
                                                  btMultiBodyLinkCollider::upcast(object1)};
    const int solver_body0 = collider[0] ? -1 : getOrInitSolverBody(*object0, info.m_timeStep);
    const int solver_body1 = collider[1] ? -1 : getOrInitSolverBody(*object1, info.m_timeStep);
    auto start_row = [&](btMultiBodySolverConstraint& row, btManifoldPoint& point) {
        row.m_orgConstraint = nullptr;
        row.m_orgDofIndex = -1;
        row.m_solverBodyIdA = solver_body0;
        row.m_solverBodyIdB = solver_body1;
        row.m_multiBodyA = collider[0] ? collider[0]->m_multiBody : nullptr;
        row.m_multiBodyB = collider[1] ? collider[1]->m_multiBody : nullptr;
        row.m_linkA = collider[0] ? collider[0]->m_link : -1;
        row.m_linkB = collider[1] ? collider[1]->m_link : -1;
        row.m_originalContactPoint = &point;
    };
    const int n = 6 + body_->getNumDofs();
    const int first = n - factor_.size();
    const bool two_directions = info.m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS;
    const int row_count = two_directions ? 3 : 2;
    for (int j = 0; j < manifold->getNumContacts(); ++j) {
        btManifoldPoint& point = manifold->getContactPoint(j);
        if (!(point.getDistance() <= manifold->getContactProcessingThreshold())) {
            point.m_appliedImpulse = 0;  // as Bullet: no warm start from a point out of reach
            point.m_prevRHS = 0;
            continue;
        }
        btPlaneSpace1(point.m_normalWorldOnB, point.m_lateralFrictionDir1, point.m_lateralFrictionDir2);
        point.m_lateralFrictionDir1.normalize();
        point.m_lateralFrictionDir2.normalize();
        const btVector3 direction[3] = {point.m_normalWorldOnB, point.m_lateralFrictionDir1,
                                        point.m_lateralFrictionDir2};

        // The point's rows, the normal one then the friction ones, and their
        // Jacobian slots in the order Bullet's set-up takes them (row by row,
        // side A then side B), so that the solver's data are laid out as
        // before.
        const int normal_index = m_multiBodyNormalContactConstraints.size();
        start_row(m_multiBodyNormalContactConstraints.expandNonInitializing(), point);
        const int friction_first = m_multiBodyFrictionContactConstraints.size();
        for (int r = 1; r < row_count; ++r)
            start_row(m_multiBodyFrictionContactConstraints.expandNonInitializing(), point);
        RowSide sides[3][2];
        for (int r = 0; r < row_count; ++r)
            for (int side = 0; side < 2; ++side) {
                if (!collider[side]) continue;
                btMultiBody* body = collider[side]->m_multiBody;
                int velocity_index = body->getCompanionId();
                if (velocity_index < 0) {
                    velocity_index = m_data.m_deltaVelocities.size();
                    body->setCompanionId(velocity_index);
                    m_data.m_deltaVelocities.resize(velocity_index + n);
                }
                sides[r][side].velocity_index = velocity_index;
                sides[r][side].jacobian_index = m_data.m_jacobians.size();
                m_data.m_jacobians.resize(m_data.m_jacobians.size() + n);
                m_data.m_deltaVelocitiesUnitImpulse.resize(m_data.m_deltaVelocitiesUnitImpulse.size() + n);
            }
        // Every row's Jacobian on each side in one walk of the side's chain,
        // then the first half of its response, y = L^-T J^T (M~ = L^T L):
        // the row's diagonal is |y|^2, the rows' coupling y_r . y_s, and the
        // second half, L^-1 y = M~^-1 J^T, is taken only where Bullet's
        // iterations need it (sim/fall_row_space_iterations.cpp).
        for (int side = 0; side < 2; ++side) {
            if (!collider[side]) continue;
            btVector3 side_direction[3];
            btScalar* jacobians[3];
            for (int r = 0; r < row_count; ++r) {
                side_direction[r] = side == 0 ? direction[r] : -direction[r];
                RowSide& row_side = sides[r][side];
                row_side.jacobian = &m_data.m_jacobians[row_side.jacobian_index];
                row_side.response = &m_data.m_deltaVelocitiesUnitImpulse[row_side.jacobian_index];
                jacobians[r] = row_side.jacobian;
            }
            const btVector3& position = side == 0 ? point.getPositionWorldOnA() : point.getPositionWorldOnB();
            fill_contact_jacobians(*collider[side]->m_multiBody, collider[side]->m_link, position,
                                   std::span<const btVector3>(side_direction, row_count),
                                   std::span<btScalar* const>(jacobians, row_count), jacobian_scratch_);
            // The Jacobian is zero off the link's path to the root: the half
            // solve visits only that path, from the link's last coordinate.
            const int leaf = nearest_coordinate_at_or_above(*collider[side]->m_multiBody, collider[side]->m_link);
            btScalar* halves[3];
            for (int r = 0; r < row_count; ++r) {
                RowSide& row_side = sides[r][side];
                for (int k = 0; k < n; ++k) row_side.response[k] = k < first ? 0.0 : row_side.jacobian[k];
                halves[r] = row_side.response + first;
                if (leaf < first) factor_.half_solve(halves[r]);
            }
            if (leaf >= first) factor_.half_solve_path(std::span<double* const>(halves, row_count), leaf - first);
        }
        half_responses_ = true;

        btMultiBodySolverConstraint& normal = m_multiBodyNormalContactConstraints[normal_index];
        build_row(normal, direction[0], point, info, false, sides[0]);
        normal.m_frictionIndex = friction_first;
        for (int r = 1; r < row_count; ++r) {
            btMultiBodySolverConstraint& friction = m_multiBodyFrictionContactConstraints[friction_first + r - 1];
            friction.m_frictionIndex = normal_index;
            build_row(friction, direction[r], point, info, true, sides[r]);
        }
        if (two_directions && (info.m_solverMode & SOLVER_DISABLE_VELOCITY_DEPENDENT_FRICTION_DIRECTION))
            point.m_contactPointFlags |= BT_CONTACT_FLAG_LATERAL_FRICTION_INITIALIZED;
    }
}

void FallConstraintSolver::build_row(btMultiBodySolverConstraint& row, const btVector3& normal, btManifoldPoint& point,
                                     const btContactSolverInfo& info, bool friction, const RowSide* sides) {
    const double h = info.m_timeStep;
    const double relaxation = info.m_sor;
    double cfm = friction ? info.m_frictionCFM : info.m_globalCfm;
    double erp = friction ? info.m_frictionERP : info.m_erp2;
    if (!friction) {
        const int flags = point.m_contactPointFlags;
        if (flags & (BT_CONTACT_FLAG_HAS_CONTACT_CFM | BT_CONTACT_FLAG_HAS_CONTACT_ERP)) {
            if (flags & BT_CONTACT_FLAG_HAS_CONTACT_CFM) cfm = point.m_contactCFM;
            if (flags & BT_CONTACT_FLAG_HAS_CONTACT_ERP) erp = point.m_contactERP;
        } else if (flags & BT_CONTACT_FLAG_CONTACT_STIFFNESS_DAMPING) {
            const double denominator = std::max<double>(
                position_fraction_ * h * point.m_combinedContactStiffness1 + point.m_combinedContactDamping1, SIMD_EPSILON);
            cfm = 1.0 / denominator;
            erp = h * point.m_combinedContactStiffness1 / denominator;
        }
    }
    cfm /= h;

    const int n = 6 + body_->getNumDofs();
    const btScalar* velocity = body_->getVelocityVector();
    double denominator[2] = {0.0, 0.0};
    double relative_velocity = 0.0, velocity_shift = 0.0;
    for (const bool side_a : {true, false}) {
        btMultiBody* body = side_a ? row.m_multiBodyA : row.m_multiBodyB;
        const btVector3& position = side_a ? point.getPositionWorldOnA() : point.getPositionWorldOnB();
        if (!body) {
            // The static side: Bullet's fixed solver body, no response.
            const btSolverBody& fixed = m_tmpSolverBodyPool[side_a ? row.m_solverBodyIdA : row.m_solverBodyIdB];
            const btVector3 arm = position - fixed.getWorldTransform().getOrigin();
            if (side_a) {
                row.m_relpos1CrossNormal = arm.cross(normal);
                row.m_contactNormal1 = normal;
                row.m_angularComponentA.setZero();
            } else {
                row.m_relpos2CrossNormal = -arm.cross(normal);
                row.m_contactNormal2 = -normal;
                row.m_angularComponentB.setZero();
            }
            continue;
        }
        const int link = side_a ? row.m_linkA : row.m_linkB;
        const btVector3 arm =
            position - (link < 0 ? body->getBasePos() : body->getLink(link).m_cachedWorldTransform.getOrigin());
        const RowSide& side = sides[side_a ? 0 : 1];
        const btScalar* jac = side.jacobian;
        const btScalar* half = side.response;  // L^-T J^T: J M~^-1 J^T = |half|^2
        for (int k = 0; k < n; ++k) {
            denominator[side_a ? 0 : 1] += half[k] * half[k];
            relative_velocity += velocity[k] * jac[k];
            velocity_shift += jac[k] * shift_[k];
        }
        if (side_a) {
            row.m_deltaVelAindex = side.velocity_index;
            row.m_jacAindex = side.jacobian_index;
            row.m_relpos1CrossNormal = arm.cross(normal);
            row.m_contactNormal1 = normal;
        } else {
            row.m_deltaVelBindex = side.velocity_index;
            row.m_jacBindex = side.jacobian_index;
            row.m_relpos2CrossNormal = -arm.cross(normal);
            row.m_contactNormal2 = -normal;
        }
    }
    const double diagonal = denominator[0] + denominator[1] + cfm;
    row.m_jacDiagABInv = diagonal > SIMD_EPSILON ? relaxation / diagonal : 0.0;  // a degenerate row is disabled
    row.m_friction = point.m_combinedFriction;

    double restitution = 0.0, distance = 0.0;
    if (!friction) {
        // From the velocity before the joint shift, as the rewrite keeps it.
        restitution = std::max<double>(0.0, restitutionCurve(relative_velocity, point.m_combinedRestitution,
                                                              info.m_restitutionVelocityThreshold));
        distance = point.getDistance() + info.m_linearSlop;
    } else if (point.m_contactPointFlags & BT_CONTACT_FLAG_FRICTION_ANCHOR) {
        distance = (point.getPositionWorldOnA() - point.getPositionWorldOnB()).dot(normal);
    }
    double positional_error = 0.0;
    double velocity_error = restitution - relative_velocity - velocity_shift;
    if (!friction && distance > 0)
        velocity_error -= distance / (position_fraction_ * h);  // speculative: may close the gap, not more
    else
        positional_error = -distance * erp / h;
    row.m_rhs = positional_error * row.m_jacDiagABInv + velocity_error * row.m_jacDiagABInv;
    row.m_rhsPenetration = 0;
    row.m_lowerLimit = friction ? -row.m_friction : 0.0;
    row.m_upperLimit = friction ? row.m_friction : 1e10;
    row.m_cfm = cfm * row.m_jacDiagABInv;
    row.m_appliedImpulse = 0;  // no articulated warm start (can_build_rows)
    row.m_appliedPushImpulse = 0;
}

// The multibody constraints' own rows (the joint-limit backstop, when on),
// as Bullet's convertContacts adds them after the contacts: they keep
// Bullet's M^-1.
void FallConstraintSolver::build_non_contact_rows(const btContactSolverInfo& info) {
    for (int i = 0; i < m_tmpNumMultiBodyConstraints; ++i) {
        m_data.m_solverBodyPool = &m_tmpSolverBodyPool;
        m_data.m_fixedBodyId = m_fixedBodyId;
        m_tmpMultiBodyConstraints[i]->createConstraintRows(m_multiBodyNonContactConstraints, m_data, info);
    }
    for (int i = 0; i < m_multiBodyNonContactConstraints.size(); ++i)
        m_multiBodyNonContactConstraints[i].m_appliedImpulse = 0;
}

}  // namespace fallrecon
