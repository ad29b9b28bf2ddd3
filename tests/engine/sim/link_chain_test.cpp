// The link chain walked once per step (sim/link_chain.hpp) must give every
// reader exactly what Bullet's own walks give, and must notice any change of
// configuration since it was walked.

#include <gtest/gtest.h>

#include <random>

#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include "body/android_builder.hpp"
#include "sim/bullet_world.hpp"
#include "sim/link_chain.hpp"
#include "sim/multibody_layout.hpp"
#include "sim/simulate_options.hpp"
#include "test_bodies.hpp"

namespace fallrecon {
namespace {

void expect_same_transform(const btTransform& a, const btTransform& b, int link) {
    for (int r = 0; r < 3; ++r) {
        EXPECT_EQ(a.getOrigin()[r], b.getOrigin()[r]) << "link " << link;
        for (int c = 0; c < 3; ++c) EXPECT_EQ(a.getBasis()[r][c], b.getBasis()[r][c]) << "link " << link;
    }
}

// The android in a random configuration (every joint moved, base turned).
void randomise(btMultiBody& mb, std::mt19937& rng) {
    std::uniform_real_distribution<double> angle(-0.8, 0.8);
    mb.setBaseWorldTransform(btTransform(btQuaternion(btVector3(0.3, 1, 0.2).normalized(), angle(rng)),
                                         btVector3(angle(rng), angle(rng), 1 + angle(rng))));
    for (int k = 0; k < mb.getNumLinks(); ++k) mb.setJointPos(k, angle(rng));
}

// The android's multibody in a world, in a random configuration.
class LinkChainTest : public ::testing::Test {
protected:
    void SetUp() override {
        std::mt19937 rng(11);
        randomise(mb, rng);
    }
    const BodyModel body = build_android(Subject{});
    const MultibodyLayout layout = make_multibody_layout(body);
    BulletWorld world{body, layout, test::floor_scene(), SimulationSettings{}};
    btMultiBody& mb = world.multibody();
};

TEST_F(LinkChainTest, GivesBulletsOwnTransformsToTheLastBit) {

    btAlignedObjectArray<btQuaternion> w2l;
    btAlignedObjectArray<btVector3> origins;
    mb.updateCollisionObjectWorldTransforms(w2l, origins);
    mb.forwardKinematics(w2l, origins);
    std::vector<btTransform> colliders, cached;
    for (int k = 0; k < mb.getNumLinks(); ++k) {
        cached.push_back(mb.getLink(k).m_cachedWorldTransform);
        colliders.push_back(mb.getLink(k).m_collider ? mb.getLink(k).m_collider->getWorldTransform() : btTransform());
    }

    LinkChain chain;
    chain.compute(mb);
    for (int i = 0; i <= mb.getNumLinks(); ++i) {
        for (int a = 0; a < 4; ++a) EXPECT_EQ(chain.world_to_local(i)[a], w2l[i][a]) << "index " << i;
        for (int a = 0; a < 3; ++a) EXPECT_EQ(chain.origin(i)[a], origins[i][a]) << "index " << i;
    }
    // Scramble what Bullet wrote, then have the chain write it again.
    const btTransform elsewhere(btQuaternion(btVector3(1, 0, 0), 1.0), btVector3(9, 9, 9));
    int with_collider = 0;
    for (int k = 0; k < mb.getNumLinks(); ++k) {
        mb.getLink(k).m_cachedWorldTransform = elsewhere;
        if (mb.getLink(k).m_collider) mb.getLink(k).m_collider->setWorldTransform(elsewhere);
    }
    chain.set_collider_transforms(mb);
    chain.set_cached_link_transforms(mb);
    for (int k = 0; k < mb.getNumLinks(); ++k) {
        expect_same_transform(mb.getLink(k).m_cachedWorldTransform, cached[k], k);
        if (!mb.getLink(k).m_collider) continue;
        ++with_collider;
        expect_same_transform(mb.getLink(k).m_collider->getWorldTransform(), colliders[k], k);
        expect_same_transform(mb.getLink(k).m_collider->getInterpolationWorldTransform(), colliders[k], k);
    }
    EXPECT_EQ(with_collider, static_cast<int>(body.segments.size()) - 1);  // the root is the base collider
}

TEST_F(LinkChainTest, IsCurrentOnlyAtTheConfigurationItWasWalkedAt) {
    LinkChain chain;
    EXPECT_FALSE(chain.current(mb));  // never walked
    chain.compute(mb);
    EXPECT_TRUE(chain.current(mb));
    mb.setJointVel(3, 2.0);  // velocities are not part of the chain
    EXPECT_TRUE(chain.current(mb));

    const double q = mb.getJointPos(mb.getNumLinks() - 1);
    mb.setJointPos(mb.getNumLinks() - 1, std::nextafter(q, 10.0));  // the last link, by one ulp
    EXPECT_FALSE(chain.current(mb));
    mb.setJointPos(mb.getNumLinks() - 1, q);
    EXPECT_TRUE(chain.current(mb));

    const btVector3 p = mb.getBasePos();
    mb.setBasePos(p + btVector3(0, 0, 1e-12));
    EXPECT_FALSE(chain.current(mb));
    mb.setBasePos(p);
    EXPECT_TRUE(chain.current(mb));
    const btQuaternion r = mb.getWorldToBaseRot();
    mb.setWorldToBaseRot(btQuaternion(r.x(), r.y(), r.z(), std::nextafter(r.w(), 2.0)));
    EXPECT_FALSE(chain.current(mb));
}

EngineOptions shared_chain(bool on) {
    EngineOptions options;
    options.constants.share_link_chain = on;
    return options;
}

// The stairwell benchmark fall (slab edges, far slab, floor, self-contacts)
// and a crouched fall whose arms land on its legs: the same to the last bit.
TEST(LinkChain, WholeFallsAreBitIdenticalWithAndWithoutSharing) {
    const SimulationResult on = test::stairwell_example_fall({}, shared_chain(true));
    const SimulationResult off = test::stairwell_example_fall({}, shared_chain(false));
    test::expect_bit_identical(on, off, "stairwell");
    EXPECT_EQ(on.settings.at("bullet.link_chain_shared"), 1.0);
    EXPECT_EQ(off.settings.at("bullet.link_chain_shared"), 0.0);

    SimulationSettings settings;
    settings.max_time_s = 0.8;
    settings.rest.kinetic_energy_J = -1.0;
    const BodyModel android = build_android(Subject{});
    const SimulationResult crouched_on =
        simulate(android, test::floor_scene(), test::crouched_shove(), settings, shared_chain(true));
    const SimulationResult crouched_off =
        simulate(android, test::floor_scene(), test::crouched_shove(), settings, shared_chain(false));
    test::expect_bit_identical(crouched_on, crouched_off, "crouched fall");
}

}  // namespace
}  // namespace fallrecon
