#include "sim/link_chain.hpp"

#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

namespace fallrecon {
namespace {

// Every position variable of a link (a revolute link has one).
template <class Visit>
void for_each_position(const btMultiBody& mb, Visit&& visit) {
    for (int k = 0; k < mb.getNumLinks(); ++k) {
        const btMultibodyLink& link = mb.getLink(k);
        for (int p = 0; p < link.m_posVarCount; ++p) visit(link.m_jointPos[p]);
    }
}

}  // namespace

void LinkChain::compute(const btMultiBody& mb) {
    const int n = mb.getNumLinks() + 1;
    world_to_local_.resize(n);
    origin_.resize(n);
    world_to_local_[0] = mb.getWorldToBaseRot();
    origin_[0] = mb.getBasePos();
    for (int k = 0; k < mb.getNumLinks(); ++k) {
        const int parent = mb.getParent(k);
        world_to_local_[k + 1] = mb.getParentToLocalRot(k) * world_to_local_[parent + 1];
        origin_[k + 1] = origin_[parent + 1] + quatRotate(world_to_local_[k + 1].inverse(), mb.getRVector(k));
    }
    base_rotation_ = mb.getWorldToBaseRot();
    base_position_ = mb.getBasePos();
    joint_positions_.clear();
    for_each_position(mb, [&](btScalar q) { joint_positions_.push_back(q); });
}

bool LinkChain::current(const btMultiBody& mb) const {
    if (static_cast<int>(origin_.size()) != mb.getNumLinks() + 1) return false;
    // The parent-to-link rotations and offsets the walk reads are Bullet's
    // caches of the joint positions (updateCacheMultiDof), so equal
    // positions mean equal inputs.
    if (!(mb.getWorldToBaseRot() == base_rotation_) || !(mb.getBasePos() == base_position_)) return false;
    std::size_t i = 0;
    bool same = true;
    for_each_position(mb, [&](btScalar q) {
        same = same && i < joint_positions_.size() && q == joint_positions_[i];
        ++i;
    });
    return same && i == joint_positions_.size();
}

btTransform LinkChain::transform(int index) const {
    const btQuaternion& q = world_to_local_[index];
    btTransform t;
    t.setIdentity();
    t.setOrigin(origin_[index]);
    t.setRotation(btQuaternion(-q.x(), -q.y(), -q.z(), q.w()));
    return t;
}

void LinkChain::set_collider_transforms(btMultiBody& mb) const {
    if (btMultiBodyLinkCollider* base = mb.getBaseCollider()) {
        const btTransform t = transform(0);
        base->setWorldTransform(t);
        base->setInterpolationWorldTransform(t);
    }
    for (int k = 0; k < mb.getNumLinks(); ++k) {
        if (btMultiBodyLinkCollider* collider = mb.getLink(k).m_collider) {
            const btTransform t = transform(k + 1);
            collider->setWorldTransform(t);
            collider->setInterpolationWorldTransform(t);
        }
    }
}

void LinkChain::set_cached_link_transforms(btMultiBody& mb) const {
    for (int k = 0; k < mb.getNumLinks(); ++k) mb.getLink(k).m_cachedWorldTransform = transform(k + 1);
}

}  // namespace fallrecon
