#pragma once
// The world rotation and COM of every link of a btMultiBody (base = index 0,
// link i = i + 1), computed once per configuration and shared.
//
// Bullet walks the same chain three times per step with the same arithmetic:
// into the colliders at the end of the step (updateCollisionObjectWorldTransforms),
// into the links' cached transforms at the start of the next
// (forwardKinematics), and the trial reads it once more (BodyState). The walk
// here is theirs term for term, so a chain computed once gives every reader
// the bits its own walk would have.

#include <vector>

#include <BulletDynamics/Featherstone/btMultiBody.h>

namespace fallrecon {

class LinkChain {
public:
    // Walks the chain at the multibody's present configuration.
    void compute(const btMultiBody& mb);
    // True when the multibody is still at the configuration of the last
    // compute() (the base pose and every joint position equal, bit for bit),
    // so that the chain is what a walk now would give.
    bool current(const btMultiBody& mb) const;

    // As btMultiBody::updateCollisionObjectWorldTransforms would set them.
    void set_collider_transforms(btMultiBody& mb) const;
    // As btMultiBody::forwardKinematics would set them (m_cachedWorldTransform).
    void set_cached_link_transforms(btMultiBody& mb) const;

    const btQuaternion& world_to_local(int index) const { return world_to_local_[index]; }
    const btVector3& origin(int index) const { return origin_[index]; }
    bool empty() const { return origin_.empty(); }

private:
    btTransform transform(int index) const;

    std::vector<btQuaternion> world_to_local_;
    std::vector<btVector3> origin_;
    // The configuration the chain was computed at.
    btQuaternion base_rotation_;
    btVector3 base_position_;
    std::vector<btScalar> joint_positions_;
};

}  // namespace fallrecon
