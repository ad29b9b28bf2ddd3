// M from the composite-rigid-body algorithm, inverted through its Cholesky
// factor, must be the matrix Bullet's own articulated-body solve applies:
// every column of M^-1 against calcAccelerationDeltasMultiDof for a unit
// generalised impulse.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>
#include <utility>

#include <Eigen/Cholesky>

#include "body/android_builder.hpp"
#include "sim/bullet_world.hpp"
#include "sim/multibody_layout.hpp"
#include "sim/multibody_mass_matrix.hpp"
#include "sim/spd_factor.hpp"
#include "test_bodies.hpp"

namespace fallrecon {
namespace {

// M, and M^-1 over all coordinates (zero base rows and columns for a fixed base).
struct InverseMass {
    MultibodyMassMatrix matrix;
    SpdFactor factor;
    Eigen::MatrixXd full;
    bool update(const btMultiBody& mb) {
        matrix.update(mb);
        if (!factor.compute(matrix.active(), matrix.active_parents())) return false;
        Eigen::MatrixXd active;
        factor.inverse(active);
        const int n = static_cast<int>(matrix.mass().rows()), first = matrix.first_active();
        full.setZero(n, n);
        full.bottomRightCorner(n - first, n - first) = active;
        return true;
    }
    const Eigen::MatrixXd& inverse() const { return full; }
    const Eigen::MatrixXd& mass() const { return matrix.mass(); }
};

// Poses the body at random joint angles and rates with a tumbling base and
// runs Bullet's articulated-body pass, whose cached factorisation
// calcAccelerationDeltasMultiDof then uses.
void random_state(btMultiBody& mb, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> angle(-1.0, 1.0);
    mb.setBaseWorldTransform(btTransform(btQuaternion(btVector3(0.3, -1.0, 0.6).normalized(), angle(rng) * 3.0),
                                         btVector3(0.2, -0.1, 1.3)));
    mb.setBaseOmega(btVector3(angle(rng), angle(rng), angle(rng)));
    mb.setBaseVel(btVector3(angle(rng), angle(rng), angle(rng)));
    for (int i = 0; i < mb.getNumLinks(); ++i) {
        mb.setJointPos(i, angle(rng));
        mb.setJointVel(i, 2.0 * angle(rng));
    }
    btAlignedObjectArray<btScalar> r;
    btAlignedObjectArray<btVector3> v;
    btAlignedObjectArray<btMatrix3x3> m;
    mb.computeAccelerationsArticulatedBodyAlgorithmMultiDof(1e-3, r, v, m, false, false, false);
}

// A Bullet world of one body, posed at random (random_state).
struct PosedBody {
    BodyModel body;
    MultibodyLayout layout;
    BulletWorld world;
    PosedBody(BodyModel b, unsigned seed)
        : body(std::move(b)), layout(make_multibody_layout(body)),
          world(body, layout, test::empty_scene(), SimulationSettings{}) {
        random_state(world.multibody(), seed);
    }
    btMultiBody& mb() { return world.multibody(); }
};

// Largest |difference| over all columns, relative to the largest entry.
double relative_difference(btMultiBody& mb, const Eigen::MatrixXd& inverse) {
    const int n = 6 + mb.getNumDofs();
    std::vector<btScalar> unit(n, 0.0), out(n, 0.0);
    btAlignedObjectArray<btScalar> r;
    btAlignedObjectArray<btVector3> v;
    double worst = 0.0;
    for (int c = 0; c < n; ++c) {
        unit[c] = 1.0;
        mb.calcAccelerationDeltasMultiDof(unit.data(), out.data(), r, v);
        unit[c] = 0.0;
        for (int k = 0; k < n; ++k) worst = std::max(worst, std::abs(out[k] - inverse(k, c)));
    }
    return worst / inverse.cwiseAbs().maxCoeff();
}

TEST(MultibodyMassMatrix, MatchesBulletsArticulatedSolveOnTheAndroid) {
    PosedBody posed(build_android(Subject{}), 1);
    btMultiBody& mb = posed.mb();
    InverseMass inverse_mass;
    for (unsigned seed : {1u, 2u, 3u}) {
        random_state(mb, seed);
        ASSERT_TRUE(inverse_mass.update(mb));
        EXPECT_LT(relative_difference(mb, inverse_mass.inverse()), 1e-9) << "seed " << seed;
        // M is symmetric and M M^-1 = I.
        const Eigen::MatrixXd& M = inverse_mass.mass();
        EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-12 * M.cwiseAbs().maxCoeff());
        EXPECT_LT((M * inverse_mass.inverse() - Eigen::MatrixXd::Identity(M.rows(), M.cols())).cwiseAbs().maxCoeff(),
                  1e-9);
        // Two coordinates on different branches of the tree are not coupled:
        // the pattern the tree factor relies on.
        const std::span<const int> parent = inverse_mass.matrix.active_parents();
        ASSERT_EQ(static_cast<int>(parent.size()), inverse_mass.matrix.active_size());
        auto related = [&](int i, int j) {
            for (int k = i; k >= 0; k = parent[k])
                if (k == j) return true;
            for (int k = j; k >= 0; k = parent[k])
                if (k == i) return true;
            return false;
        };
        int unrelated = 0;
        for (int i = 0; i < M.rows(); ++i)
            for (int j = 0; j < M.cols(); ++j)
                if (!related(i, j)) {
                    EXPECT_EQ(M(i, j), 0.0) << i << ", " << j;
                    ++unrelated;
                }
        EXPECT_GT(unrelated, M.size() / 3);  // the android is far from a chain
    }
}

TEST(MultibodyMassMatrix, MatchesBulletOnMultiDofChain) {
    PosedBody posed(test::chain(), 11);
    InverseMass inverse_mass;
    ASSERT_TRUE(inverse_mass.update(posed.mb()));
    EXPECT_LT(relative_difference(posed.mb(), inverse_mass.inverse()), 1e-9);
}

// The base's kinetic energy must come out as the rigid body's: M's base
// block is the whole body's mass and inertia when every joint is straight.
TEST(MultibodyMassMatrix, BaseBlockHoldsTheTotalMass) {
    PosedBody posed(build_android(Subject{}), 5);
    btMultiBody& mb = posed.mb();
    InverseMass inverse_mass;
    ASSERT_TRUE(inverse_mass.update(mb));
    double total = mb.getBaseMass();
    for (int i = 0; i < mb.getNumLinks(); ++i) total += mb.getLink(i).m_mass;
    const Eigen::MatrixXd& M = inverse_mass.mass();
    for (int k = 3; k < 6; ++k) EXPECT_NEAR(M(k, k), total, 1e-9 * total);
}

TEST(MultibodyMassMatrix, FixedBaseHasNoBaseCoordinates) {
    BodyModel body = test::pendulum();
    body.base = BaseType::fixed;
    PosedBody posed(std::move(body), 9);
    btMultiBody& mb = posed.mb();
    InverseMass inverse_mass;
    ASSERT_TRUE(inverse_mass.update(mb));
    EXPECT_EQ(inverse_mass.inverse().topRows(6).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_LT(relative_difference(mb, inverse_mass.inverse()), 1e-9);
}

}  // namespace
}  // namespace fallrecon

namespace fallrecon {
namespace {

TEST(SpdFactor, SolvesAndInvertsARandomSpdMatrix) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const int n = 17;
    Eigen::MatrixXd b(n, n);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) b(i, j) = u(rng);
    const Eigen::MatrixXd a = b * b.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    SpdFactor factor;
    ASSERT_TRUE(factor.compute(a));
    Eigen::VectorXd x(n);
    for (int i = 0; i < n; ++i) x(i) = u(rng);
    Eigen::VectorXd solved = x;
    factor.solve(solved.data());
    EXPECT_LT((a * solved - x).cwiseAbs().maxCoeff(), 1e-10);
    Eigen::MatrixXd inverse;
    factor.inverse(inverse);
    EXPECT_LT((a * inverse - Eigen::MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff(), 1e-10);
}

// A matrix with the sparsity of a tree (A = LᵀL for a random L whose rows
// hold only the ancestors): the tree factor solves it as the dense one does,
// and reads nothing outside the pattern (those entries are poisoned).
TEST(SpdFactor, FactorsATreeSparseMatrixWithoutFillIn) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    // Two chains off a three-coordinate trunk, and a branch off the first.
    const std::vector<int> parent = {-1, 0, 1, 2, 3, 4, 2, 6, 7, 4, 9};
    const int n = static_cast<int>(parent.size());
    auto is_ancestor = [&](int a, int i) {
        for (int j = parent[i]; j >= 0; j = parent[j])
            if (j == a) return true;
        return false;
    };
    Eigen::MatrixXd lower = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i) {
        lower(i, i) = 1.0 + std::abs(u(rng));
        for (int j = 0; j < i; ++j)
            if (is_ancestor(j, i)) lower(i, j) = u(rng);
    }
    Eigen::MatrixXd a = lower.transpose() * lower;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            if (i != j && !is_ancestor(i, j) && !is_ancestor(j, i)) {
                EXPECT_LT(std::abs(a(i, j)), 1e-15) << i << ", " << j;  // the pattern holds
                a(i, j) = std::nan("");
            }
    SpdFactor tree;
    ASSERT_TRUE(tree.compute(a, parent));
    Eigen::VectorXd x(n);
    for (int i = 0; i < n; ++i) x(i) = i == 8 ? 1.0 : 0.0;  // sparse, as a contact Jacobian is
    Eigen::VectorXd solved = x;
    tree.solve(solved.data());
    const Eigen::MatrixXd clean = lower.transpose() * lower;
    EXPECT_LT((clean * solved - x).cwiseAbs().maxCoeff(), 1e-12);
    Eigen::MatrixXd inverse;
    tree.inverse(inverse);
    EXPECT_LT((clean * inverse - Eigen::MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_THROW(tree.compute(clean, std::vector<int>{0, 0}), std::logic_error);  // wrong size
}

// The solve in halves: y = L^-T x is zero off the path of a sparse x to the
// root (and the half solve along that path alone gives it), y_a . y_b =
// a^T A^-1 b, and completing y is solve(), bit for bit.
// Two chains off a three-coordinate trunk, and a branch off the first.
const std::vector<int> kTree = {-1, 0, 1, 2, 3, 4, 2, 6, 7, 4, 9};

// A random SPD matrix LᵀL with the tree's pattern (L non-zero only at a
// coordinate's ancestors).
Eigen::MatrixXd random_tree_matrix(const std::vector<int>& parent, std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const int n = static_cast<int>(parent.size());
    Eigen::MatrixXd lower = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i) {
        lower(i, i) = 1.0 + std::abs(u(rng));
        for (int j = parent[i]; j >= 0; j = parent[j]) lower(i, j) = u(rng);
    }
    return lower.transpose() * lower;
}

TEST(SpdFactor, HalfSolvesGiveTheInverseFormAndCompleteToTheSolve) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const std::vector<int>& parent = kTree;
    const int n = static_cast<int>(parent.size());
    const Eigen::MatrixXd a = random_tree_matrix(parent, rng);
    SpdFactor tree;
    ASSERT_TRUE(tree.compute(a, parent));
    // x on coordinate 8 (path 8, 7, 6, 2, 1, 0) and b dense.
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n), b(n);
    x(8) = u(rng);
    x(6) = u(rng);
    for (int i = 0; i < n; ++i) b(i) = u(rng);
    Eigen::VectorXd yx = x, yb = b;
    tree.half_solve(yx.data());
    tree.half_solve(yb.data());
    Eigen::VectorXd path = x;  // x is on 8's path (8, 7, 6, 2, 1, 0)
    tree.half_solve_path(path.data(), 8);
    for (int i = 0; i < n; ++i) EXPECT_EQ(path(i), yx(i)) << i;
    // Three columns on that path at once (one of them zero at coordinate
    // 8) give what each gives alone.
    Eigen::VectorXd first = x, second = 2.0 * x, third = x;
    third(8) = 0.0;
    third(1) = u(rng);
    Eigen::VectorXd third_alone = third;
    tree.half_solve_path(third_alone.data(), 8);
    double* columns[3] = {first.data(), second.data(), third.data()};
    tree.half_solve_path(std::span<double* const>(columns, 3), 8);
    Eigen::VectorXd second_alone = 2.0 * x;
    tree.half_solve_path(second_alone.data(), 8);
    for (int i = 0; i < n; ++i) {
        EXPECT_EQ(first(i), yx(i)) << i;
        EXPECT_EQ(second(i), second_alone(i)) << i;
        EXPECT_EQ(third(i), third_alone(i)) << i;
    }
    for (const int off_path : {3, 4, 5, 9, 10}) EXPECT_EQ(yx(off_path), 0.0) << off_path;
    const double form = x.dot(a.ldlt().solve(b));
    EXPECT_NEAR(yx.dot(yb), form, 1e-12 * std::max(1.0, std::abs(form)));
    Eigen::VectorXd whole = b;
    tree.solve(whole.data());
    tree.complete_solve(yb.data());
    for (int i = 0; i < n; ++i) EXPECT_EQ(yb(i), whole(i)) << i;
}

// The factor of a + diag(shift) taken from a in place is the factor of the
// shifted copy, bit for bit (the solver's M~ = M + h G from the shared M).
TEST(SpdFactor, ADiagonalShiftGivesTheShiftedMatrixsFactor) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const std::vector<int>& parent = kTree;
    const int n = static_cast<int>(parent.size());
    const Eigen::MatrixXd a = random_tree_matrix(parent, rng);
    std::vector<double> shift(n, 0.0);
    for (const int i : {1, 4, 8, 10}) shift[i] = 0.3 * (1.0 + u(rng));  // some DOFs only, as the rows
    Eigen::MatrixXd shifted = a;
    for (int i = 0; i < n; ++i) shifted(i, i) += shift[i];
    SpdFactor in_place, copied;
    ASSERT_TRUE(in_place.compute(a, parent, shift));
    ASSERT_TRUE(copied.compute(shifted, parent));
    Eigen::MatrixXd inverse_in_place, inverse_copied;
    in_place.inverse(inverse_in_place);
    copied.inverse(inverse_copied);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) EXPECT_EQ(inverse_in_place(i, j), inverse_copied(i, j)) << i << ", " << j;
    EXPECT_LT((shifted * inverse_in_place - Eigen::MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_THROW(in_place.compute(a, parent, std::vector<double>(n - 1, 0.0)), std::logic_error);
}

TEST(SpdFactor, RejectsAnIndefiniteMatrix) {
    Eigen::MatrixXd a(2, 2);
    a << 1.0, 2.0, 2.0, 1.0;
    SpdFactor factor;
    EXPECT_FALSE(factor.compute(a));
}

}  // namespace
}  // namespace fallrecon
