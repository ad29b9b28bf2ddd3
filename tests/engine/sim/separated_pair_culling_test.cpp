// The separating-axis culling (sim/separated_pair_culling.hpp) must never
// prove apart two shapes GJK finds within reach, and must change no result:
// whole falls with and without it are bit-identical.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>

#include "body/android_builder.hpp"
#include "scene/case_body.hpp"
#include "scene/case_json.hpp"
#include "sim/ellipsoid_shape.hpp"
#include "sim/separated_pair_culling.hpp"
#include "sim/simulate_options.hpp"
#include "test_bodies.hpp"

namespace fallrecon {
namespace {

// GJK's distance between the two shapes with their margins, as Bullet's
// convex-convex algorithm measures it (negative: penetration depth).
double gjk_distance(const btConvexShape& a, const btTransform& ta, const btConvexShape& b, const btTransform& tb) {
    btVoronoiSimplexSolver simplex;
    btGjkEpaPenetrationDepthSolver epa;
    btGjkPairDetector detector(&a, &b, &simplex, &epa);
    btGjkPairDetector::ClosestPointInput input;
    input.m_transformA = ta;
    input.m_transformB = tb;
    btPointCollector output;
    detector.getClosestPoints(input, output, nullptr);
    return output.m_hasResult ? output.m_distance : std::numeric_limits<double>::quiet_NaN();
}

btTransform random_pose(std::mt19937_64& rng, double spread) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    btQuaternion q(u(rng), u(rng), u(rng), u(rng));
    if (q.length2() < 1e-6) q = btQuaternion::getIdentity();
    q.normalize();
    return btTransform(q, btVector3(spread * u(rng), spread * u(rng), spread * u(rng)));
}

// Thousands of random placements of limb-sized ellipsoids (with an offset
// pose in their collider frame, as the android's) against each other and a
// slab: the bound never exceeds GJK's distance, and for pairs more than a
// few centimetres apart it usually proves the separation.
TEST(SeparatedPairCulling, TheBoundNeverExceedsTheGjkDistance) {
    std::mt19937_64 rng(7);
    const EllipsoidShape thigh(btVector3(0.07, 0.08, 0.22), 0.01,
                               btTransform(btQuaternion(btVector3(1, 0, 0), 0.3), btVector3(0.0, 0.01, -0.02)));
    const EllipsoidShape arm(btVector3(0.04, 0.045, 0.15), 0.01);
    btBoxShape slab(btVector3(1.0, 0.6, 0.1));
    slab.setMargin(0.005);
    int far_pairs = 0, far_proved = 0, violations = 0;
    double worst = -1.0;
    for (int trial = 0; trial < 4000; ++trial) {
        const bool with_box = trial % 2 == 1;
        const btConvexShape& a = thigh;
        const btConvexShape& b = with_box ? static_cast<const btConvexShape&>(slab) : arm;
        const btTransform ta = random_pose(rng, with_box ? 1.0 : 0.35);
        const btTransform tb = with_box ? btTransform::getIdentity() : random_pose(rng, 0.35);
        const double distance = gjk_distance(a, ta, b, tb);
        ASSERT_TRUE(std::isfinite(distance));
        const double bound = separating_axis_gap(a, ta, b, tb);
        if (bound > distance + 1e-9) ++violations;
        worst = std::max(worst, bound - distance);
        if (distance > 0.05) {
            ++far_pairs;
            if (bound > 0.01) ++far_proved;
        }
    }
    std::printf("MEASURED %d of %d pairs more than 5 cm apart proved 1 cm apart; largest bound - distance %.3g m\n",
                far_proved, far_pairs, worst);
    EXPECT_EQ(violations, 0) << "largest bound - distance " << worst << " m";
    EXPECT_GT(far_pairs, 500);
    EXPECT_GT(far_proved, far_pairs * 7 / 10);
}

TEST(SeparatedPairCulling, ProvesNothingForOtherShapesOrCoincidentCentres) {
    const EllipsoidShape ball(btVector3(0.1, 0.1, 0.1), 0.01);
    const btSphereShape sphere(0.1);
    const btTransform far(btQuaternion::getIdentity(), btVector3(5, 0, 0));
    EXPECT_EQ(separating_axis_gap(ball, btTransform::getIdentity(), sphere, far),
              -std::numeric_limits<double>::infinity());
    EXPECT_EQ(separating_axis_gap(ball, btTransform::getIdentity(), ball, btTransform::getIdentity()),
              -std::numeric_limits<double>::infinity());
    // Two unit-free balls 1 m apart centre to centre: 0.8 m between surfaces.
    const btTransform one(btQuaternion::getIdentity(), btVector3(1, 0, 0));
    EXPECT_NEAR(separating_axis_gap(ball, btTransform::getIdentity(), ball, one), 0.8, 1e-12);
}

EngineOptions culling(bool on) {
    EngineOptions options;
    options.constants.cull_separated_pairs = on;
    return options;
}

// The stairwell fall of the speed benchmark (slab edges, the far slab, the
// floor below) and a crouched fall whose arms land on its legs (segment
// pairs that touch and part): the same result to the last bit.
TEST(SeparatedPairCulling, WholeFallsAreBitIdenticalWithAndWithoutIt) {
    const Case stairwell = load_case(std::string(FALLRECON_SOURCE_DIR) + "/cases/examples/stairwell_fall.json", {});
    const BodyModel stairwell_body = build_case_body(stairwell);
    const SimulationResult on = simulate(stairwell_body, stairwell.scene, stairwell.initial, stairwell.settings, culling(true));
    const SimulationResult off =
        simulate(stairwell_body, stairwell.scene, stairwell.initial, stairwell.settings, culling(false));
    test::expect_bit_identical(on, off, "stairwell");
    EXPECT_EQ(on.settings.at("collision.separating_axis_culling"), 1.0);
    EXPECT_EQ(off.settings.at("collision.separating_axis_culling"), 0.0);
    EXPECT_EQ(off.settings.at("collision.pair_tests_culled"), 0.0);  // not installed: nothing counted
    EXPECT_EQ(off.settings.at("collision.pair_tests_run"), 0.0);
    const double culled = on.settings.at("collision.pair_tests_culled");
    const double run = on.settings.at("collision.pair_tests_run");
    std::printf("MEASURED stairwell: %.0f pair tests culled, %.0f run by GJK\n", culled, run);
    EXPECT_GT(culled, run);  // measured 19210 against 2453

    const InitialConditions crouched = test::crouched_shove();
    SimulationSettings settings;
    settings.max_time_s = 0.8;
    settings.rest.kinetic_energy_J = -1.0;
    const BodyModel android = build_android(Subject{});
    const SimulationResult crouched_on = simulate(android, test::floor_scene(), crouched, settings, culling(true));
    const SimulationResult crouched_off = simulate(android, test::floor_scene(), crouched, settings, culling(false));
    test::expect_bit_identical(crouched_on, crouched_off, "crouched fall");
    int self_contacts = 0;
    const auto& names = crouched_on.segment_names;
    for (const auto& contact : crouched_on.contacts)
        if (std::find(names.begin(), names.end(), contact.other) != names.end()) ++self_contacts;
    EXPECT_GT(self_contacts, 0);
    EXPECT_GT(crouched_on.settings.at("collision.pair_tests_culled"), 0.0);
}

// An ellipsoid dropped 1 m onto a plane (no other pair in the world): the
// plane test is culled while it falls, runs once it is near, and the drop
// ends the same to the last bit as with Bullet's test every step.
TEST(SeparatedPairCulling, AFallOntoAPlaneIsCulledAboveItAndBitIdentical) {
    InitialConditions drop;
    drop.lift_m = 1.0;
    SimulationSettings settings;
    settings.max_time_s = 1.0;
    const BodyModel ball = test::single_ellipsoid();
    const SimulationResult on = simulate(ball, test::floor_scene(), drop, settings, culling(true));
    const SimulationResult off = simulate(ball, test::floor_scene(), drop, settings, culling(false));
    test::expect_bit_identical(on, off, "ellipsoid onto a plane");
    ASSERT_FALSE(on.contacts.empty());
    EXPECT_EQ(on.contacts.front().other, "floor");
    const double culled = on.settings.at("collision.pair_tests_culled");
    const double run = on.settings.at("collision.pair_tests_run");
    std::printf("MEASURED ellipsoid onto a plane: %.0f plane tests culled, %.0f run\n", culled, run);
    // Free fall from 1 m lasts 0.45 s (about 108 steps) before the ball is
    // within the contact threshold.
    EXPECT_GT(culled, 90.0);
    EXPECT_GT(run, 0.0);
}

}  // namespace
}  // namespace fallrecon
