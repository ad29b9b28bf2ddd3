#pragma once
// Factor of a small symmetric positive-definite matrix with the sparsity
// of a kinematic tree (a multibody's mass matrix), with the solves the
// engine needs.
//
// Why LᵀL and not Cholesky's LLᵀ: M couples two coordinates only when one
// is an ancestor of the other. Factoring from the leaves up (Featherstone,
// Rigid Body Dynamics Algorithms, §6.5, "LTL") keeps that pattern in L with
// no fill-in, so the factorisation takes about half the sum of squared
// depths in multiply-adds and a solve twice the sum of depths, instead of
// n³/6 and n² for a dense matrix (with the base's six coordinates first,
// LLᵀ fills in completely). Plain loops over the factor's rows, packed in
// ancestor order: at this size Eigen's blocked dynamic-size routines cost
// several times as much (measured with callgrind on the stairwell trial).

#include <Eigen/Core>
#include <span>
#include <vector>

namespace fallrecon {

class SpdFactor {
public:
    // Factors a, reading only the entries (i, j) with j == i or j an
    // ancestor of i: parent[i] < i, or -1 for a root; an empty span treats
    // a as dense (each coordinate the parent of the next). False if a is not
    // positive definite.
    bool compute(const Eigen::Ref<const Eigen::MatrixXd>& a, std::span<const int> parent = {});
    // Factors a + diag(shift) (shift of length size of a), without a copy
    // of a: bit for bit the factor of the shifted matrix.
    bool compute(const Eigen::Ref<const Eigen::MatrixXd>& a, std::span<const int> parent, std::span<const double> shift);
    int size() const { return n_; }
    // x <- A^-1 x, x of length size().
    void solve(double* x) const;
    // solve() in its two halves, A^-1 = L^-1 L^-T: half_solve gives
    // y = L^-T x, so that a^T A^-1 b = y_a . y_b without the second half,
    // and complete_solve then A^-1 x = L^-1 y. The first half is cheap for
    // a sparse x (a contact's Jacobian: y is zero off the contact's path to
    // the root, where x is); the second is a full pass. Together they are
    // solve(), bit for bit.
    void half_solve(double* x) const;
    void complete_solve(double* x) const;
    // half_solve for an x that is zero but on coordinate leaf and its
    // ancestors (a contact Jacobian: the contact's link and the path to the
    // root): only those are visited; the same values as half_solve.
    void half_solve_path(double* x, int leaf) const;
    // The same for several such x on the same path at once (a contact
    // point's rows): the factor's entries are read once for all of them,
    // each column with the arithmetic of half_solve_path.
    void half_solve_path(std::span<double* const> columns, int leaf) const;
    // A^-1, dense.
    void inverse(Eigen::MatrixXd& out) const;

private:
    void set_structure(std::span<const int> parent);
    bool factor();  // diagonal_ and below_ hold the matrix's pattern
    int n_ = 0;
    std::vector<int> parent_;
    // Row i's proper ancestors, nearest first: ancestors_[begin_[i] .. begin_[i + 1]).
    std::vector<int> ancestors_, begin_;
    // L: its diagonal, and row i's entries below it in the order of i's
    // ancestors, below_[begin_[i] .. begin_[i + 1]).
    std::vector<double> diagonal_, below_;
};

}  // namespace fallrecon
