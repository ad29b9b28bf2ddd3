#include "sim/spd_factor.hpp"

#include <cmath>
#include <stdexcept>

namespace fallrecon {

void SpdFactor::set_structure(std::span<const int> parent) {
    if (!parent.empty() && static_cast<int>(parent.size()) != n_)
        throw std::logic_error("SpdFactor: the parent list does not match the matrix size");
    bool same = static_cast<int>(parent_.size()) == n_;
    for (int i = 0; same && i < n_; ++i) same = parent_[i] == (parent.empty() ? i - 1 : parent[i]);
    if (same) return;
    for (int i = 0; i < static_cast<int>(parent.size()); ++i)
        if (parent[i] < -1 || parent[i] >= i) throw std::logic_error("SpdFactor: a parent must come before its child");
    parent_.resize(n_);
    for (int i = 0; i < n_; ++i) parent_[i] = parent.empty() ? i - 1 : parent[i];
    ancestors_.clear();
    begin_.assign(1, 0);
    for (int i = 0; i < n_; ++i) {
        for (int j = parent_[i]; j >= 0; j = parent_[j]) ancestors_.push_back(j);
        begin_.push_back(static_cast<int>(ancestors_.size()));
    }
}

bool SpdFactor::compute(const Eigen::Ref<const Eigen::MatrixXd>& a, std::span<const int> parent) {
    n_ = static_cast<int>(a.rows());
    set_structure(parent);
    diagonal_.resize(n_);
    below_.resize(ancestors_.size());
    for (int i = 0; i < n_; ++i) {
        diagonal_[i] = a(i, i);
        for (int p = begin_[i]; p < begin_[i + 1]; ++p) below_[p] = a(i, ancestors_[p]);
    }
    return factor();
}

bool SpdFactor::compute(const Eigen::Ref<const Eigen::MatrixXd>& a, std::span<const int> parent,
                        std::span<const double> shift) {
    n_ = static_cast<int>(a.rows());
    if (static_cast<int>(shift.size()) != n_) throw std::logic_error("SpdFactor: the shift does not match the matrix size");
    set_structure(parent);
    diagonal_.resize(n_);
    below_.resize(ancestors_.size());
    for (int i = 0; i < n_; ++i) {
        diagonal_[i] = a(i, i) + shift[i];
        for (int p = begin_[i]; p < begin_[i + 1]; ++p) below_[p] = a(i, ancestors_[p]);
    }
    return factor();
}

bool SpdFactor::factor() {
    // Leaves first: row k's pivot, then its entries, then the update of
    // every ancestor pair (i, j) of k, j an ancestor of i or i itself. The
    // ancestors of i are the rest of k's list after i, so row i's entries
    // line up with the tail of row k's.
    for (int k = n_ - 1; k >= 0; --k) {
        if (!(diagonal_[k] > 0.0)) return false;
        const double d = std::sqrt(diagonal_[k]);
        diagonal_[k] = d;
        double* lk = &below_[begin_[k]];
        const int length = begin_[k + 1] - begin_[k];
        for (int p = 0; p < length; ++p) lk[p] /= d;
        for (int p = 0; p < length; ++p) {
            const int i = ancestors_[begin_[k] + p];
            const double lki = lk[p];
            diagonal_[i] -= lki * lki;
            // Rows i and k do not overlap (i is an ancestor of k): said to
            // the compiler, which then vectorises the update (bit-identical).
            double* __restrict li = &below_[begin_[i]];
            const double* __restrict tail = lk + p + 1;
            const int count = length - p - 1;
            for (int q = 0; q < count; ++q) li[q] -= lki * tail[q];
        }
    }
    return true;
}

void SpdFactor::solve(double* x) const {
    half_solve(x);
    complete_solve(x);
}

void SpdFactor::half_solve(double* x) const {
    // A = LᵀL: Lᵀ y = x from the leaves (a coordinate's value is final once
    // all its descendants, which come after it, have been subtracted).
    for (int k = n_ - 1; k >= 0; --k) {
        const double y = x[k] / diagonal_[k];
        x[k] = y;
        if (y == 0.0) continue;  // a sparse right-hand side: nothing to pass up
        for (int p = begin_[k]; p < begin_[k + 1]; ++p) x[ancestors_[p]] -= below_[p] * y;
    }
}

void SpdFactor::half_solve_path(double* x, int leaf) const { half_solve_path(std::span<double* const>(&x, 1), leaf); }

void SpdFactor::half_solve_path(std::span<double* const> columns, int leaf) const {
    // Off the path x stays zero: no coordinate there has a non-zero
    // descendant. On it, half_solve's steps in its order (leaf first, then
    // the ancestors, nearest first: descending), each column skipping its
    // updates where its y is zero, as half_solve does.
    constexpr int most = 4;
    const int count = static_cast<int>(columns.size());
    if (count > most) {
        for (double* x : columns) half_solve_path(x, leaf);
        return;
    }
    auto step = [&](int k) {
        double y[most];
        for (int c = 0; c < count; ++c) {
            y[c] = columns[c][k] / diagonal_[k];
            columns[c][k] = y[c];
        }
        for (int p = begin_[k]; p < begin_[k + 1]; ++p) {
            const int i = ancestors_[p];
            const double b = below_[p];
            for (int c = 0; c < count; ++c)
                if (y[c] != 0.0) columns[c][i] -= b * y[c];
        }
    };
    step(leaf);
    for (int p = begin_[leaf]; p < begin_[leaf + 1]; ++p) step(ancestors_[p]);
}

void SpdFactor::complete_solve(double* x) const {
    // L x = y from the root.
    for (int k = 0; k < n_; ++k) {
        double v = x[k];
        for (int p = begin_[k]; p < begin_[k + 1]; ++p) v -= below_[p] * x[ancestors_[p]];
        x[k] = v / diagonal_[k];
    }
}

void SpdFactor::inverse(Eigen::MatrixXd& out) const {
    out.setIdentity(n_, n_);
    for (int c = 0; c < n_; ++c) solve(out.col(c).data());
}

}  // namespace fallrecon
