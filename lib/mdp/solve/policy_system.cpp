#include "mdp/solve/policy_system.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "mdp/solve/parallel.hpp"
#include "mdp/solve/row_dot.hpp"

namespace mdp {

namespace {
constexpr double kUnit = std::numeric_limits<double>::epsilon() / 2;  // unit roundoff u
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Where the nonzeros of entry i of a system's rows() are, and the inner product of that row
// with x (summed from zero in index order, as every kernel of the solvers). N > 0 when every
// row of the model has N nonzeros: the offsets are then computed instead of loaded.
//
// In the model, at row rows[i]'s nonzeros (scattered: no prefetch, which would fetch the
// model's next row rather than the policy's).
template <int N>
struct ModelRows {
  const NonzeroIndex* nz;
  const RowIndex* rows;
  const StateIndex* next;
  const double* prob;
  std::pair<NonzeroIndex, NonzeroIndex> range(std::size_t i) const noexcept {
    return row_range<N>(nz, rows[i]);
  }
  double dot(const double* x, NonzeroIndex b, NonzeroIndex e) const noexcept {
    double row = 0.0;
    for (NonzeroIndex j = b; j < e; ++j) row += prob[j] * x[next[j]];
    return row;
  }
};

// In a `CompactRows` copy, at entry i's (contiguous: the gathers are prefetched ahead, as in
// the sweeps, clamped to the copy's end).
template <int N>
struct CopiedRows {
  const std::size_t* row_nz;
  const StateIndex* next;
  const double* prob;
  NonzeroIndex last;
  std::pair<NonzeroIndex, NonzeroIndex> range(std::size_t i) const noexcept {
    return row_range<N>(row_nz, static_cast<std::int64_t>(i));
  }
  double dot(const double* x, NonzeroIndex b, NonzeroIndex e) const noexcept {
    return row_dot(prob, next, x, b, e, last);
  }
};
}  // namespace

CompactRows::CompactRows(const PolicySystem& sys) {
  const Mdp& m = sys.mdp();
  const auto& rows = sys.rows();
  row_nz_.resize(rows.size() + 1);
  row_nz_[0] = 0;
  for (std::size_t i = 0; i < rows.size(); ++i)
    row_nz_[i + 1] = row_nz_[i] + static_cast<std::size_t>(m.nz_end(rows[i]) - m.nz_begin(rows[i]));
  next_.resize(row_nz_.back());
  prob_.resize(row_nz_.back());
  const auto next = m.next_states();
  const auto prob = m.probabilities();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto b = static_cast<std::ptrdiff_t>(m.nz_begin(rows[i]));
    const auto n = static_cast<std::ptrdiff_t>(row_nz_[i + 1] - row_nz_[i]);
    const auto at = static_cast<std::ptrdiff_t>(row_nz_[i]);
    std::copy_n(next.begin() + b, n, next_.begin() + at);
    std::copy_n(prob.begin() + b, n, prob_.begin() + at);
  }
}

bool CompactRows::worthwhile(const PolicySystem& sys) noexcept {
  return 2 * sys.nonzeros() <= static_cast<std::size_t>(sys.mdp().num_nonzeros());
}

PolicySystem::PolicySystem(const Mdp& m, const Policy& policy) : m_(&m), gamma_(m.discount()) {
  validate_policy(m, policy);
  const StateIndex S = m.num_states();
  offsets_.resize(static_cast<std::size_t>(S) + 1);
  rows_.reserve(static_cast<std::size_t>(S));
  for (StateIndex s = 0; s < S; ++s) {
    offsets_[s] = rows_.size();
    if (policy[s] != kNoRow) rows_.push_back(policy[s]);
  }
  offsets_[S] = rows_.size();
  weights_.assign(rows_.size(), 1.0);
  finish();
}

PolicySystem::PolicySystem(const Mdp& m, const StochasticPolicy& policy)
    : m_(&m), gamma_(m.discount()) {
  validate_policy(m, policy);
  const StateIndex S = m.num_states();
  offsets_.resize(static_cast<std::size_t>(S) + 1);
  for (StateIndex s = 0; s < S; ++s) {
    offsets_[s] = rows_.size();
    for (RowIndex k = m.row_begin(s); k < m.row_end(s); ++k)
      if (policy[k] > 0.0) {
        rows_.push_back(k);
        weights_.push_back(policy[k]);
      }
  }
  offsets_[S] = rows_.size();
  finish();
}

void PolicySystem::finish() {
  const StateIndex S = m_->num_states();
  const auto n = static_cast<std::size_t>(S);
  b_.assign(n, 0.0);
  abs_r_.assign(n, 0.0);
  diag_.assign(n, 1.0);
  terms_.assign(n, 1);
  const auto r = m_->expected_rewards();
  const auto next = m_->next_states();
  const auto prob = m_->probabilities();
  nonzeros_ = 0;
  for (StateIndex s = 0; s < S; ++s) {
    double b = 0.0, ab = 0.0, self = 0.0;
    int terms = 0;
    for (std::size_t i = offsets_[s]; i < offsets_[s + 1]; ++i) {
      const RowIndex k = rows_[i];
      const double w = weights_[i];
      b += w * r[k];
      ab += w * std::abs(r[k]);
      for (NonzeroIndex j = m_->nz_begin(k); j < m_->nz_end(k); ++j)
        if (next[j] == s) self += w * prob[j];
      terms += static_cast<int>(m_->nz_end(k) - m_->nz_begin(k)) + 2;
      nonzeros_ += static_cast<std::size_t>(m_->nz_end(k) - m_->nz_begin(k));
    }
    b_[s] = b;
    abs_r_[s] = ab;
    diag_[s] = 1.0 - gamma_ * self;
    terms_[s] = terms + 4;
    ++nonzeros_;
  }
}

void PolicySystem::multiply(const double* x, double* y, const CompactRows* rows) const {
  with_row_length(m_->uniform_row_nonzeros(), [&](auto n) {
    constexpr int N = decltype(n)::value;
    if (rows)
      multiply_rows(CopiedRows<N>{rows->row_nz_.data(), rows->next_.data(), rows->prob_.data(),
                                  static_cast<NonzeroIndex>(rows->prob_.size()) - 1},
                    x, y);
    else
      multiply_rows(ModelRows<N>{m_->row_nonzeros().data(), rows_.data(), m_->next_states().data(),
                                 m_->probabilities().data()},
                    x, y);
  });
}

template <class Rows>
void PolicySystem::multiply_rows(const Rows& rows, const double* x, double* y) const {
  const StateIndex S = m_->num_states();
  const double* w = weights_.data();
  const double g = gamma_;
#pragma omp parallel for schedule(static) if (static_cast <std::int64_t>(nonzeros_) >= \
                                              kParallelWork)
  for (StateIndex s = 0; s < S; ++s) {
    double acc = 0.0;
    for (std::size_t i = offsets_[s]; i < offsets_[s + 1]; ++i) {
      const auto [b, e] = rows.range(i);
      acc += w[i] * rows.dot(x, b, e);
    }
    y[s] = x[s] - g * acc;
  }
}

double PolicySystem::residual_bound(const std::vector<double>& x, std::vector<double>* r,
                                    bool rhs_ones, const CompactRows* rows) const {
  double* out = r ? r->data() : nullptr;
  return with_row_length(m_->uniform_row_nonzeros(), [&](auto n) {
    constexpr int N = decltype(n)::value;
    if (rows)
      return residual_bound_rows(
          CopiedRows<N>{rows->row_nz_.data(), rows->next_.data(), rows->prob_.data(),
                        static_cast<NonzeroIndex>(rows->prob_.size()) - 1},
          x, out, rhs_ones);
    return residual_bound_rows(ModelRows<N>{m_->row_nonzeros().data(), rows_.data(),
                                            m_->next_states().data(), m_->probabilities().data()},
                               x, out, rhs_ones);
  });
}

template <class Rows>
double PolicySystem::residual_bound_rows(const Rows& rows, const std::vector<double>& x,
                                         double* out, bool rhs_ones) const {
  const StateIndex S = m_->num_states();
  const StateIndex* next = rows.next;
  const double* prob = rows.prob;
  const double g = gamma_;
  double bound = 0.0;
#pragma omp parallel for schedule(static) \
    reduction(max                         \
              : bound) if (static_cast <std::int64_t>(nonzeros_) >= kParallelWork)
  for (StateIndex s = 0; s < S; ++s) {
    if (offsets_[s] == offsets_[s + 1]) {  // terminal: the equation is x_s = 0
      if (out) out[s] = -x[s];
      // A NaN must not vanish in the max (std::max(b, NaN) is b): it makes the bound infinite.
      bound = std::isnan(x[s]) ? kInfinity : std::max(bound, std::abs(x[s]));
      continue;
    }
    double acc = 0.0, abs_acc = 0.0;
    for (std::size_t i = offsets_[s]; i < offsets_[s + 1]; ++i) {
      const auto [j0, j1] = rows.range(i);
      double row = 0.0, abs_row = 0.0;
      for (NonzeroIndex j = j0; j < j1; ++j) {
        row += prob[j] * x[next[j]];
        abs_row += prob[j] * std::abs(x[next[j]]);
      }
      acc += weights_[i] * row;
      abs_acc += weights_[i] * abs_row;
    }
    const double b = rhs_ones ? 1.0 : b_[s];
    const double res = b - (x[s] - g * acc);
    if (out) out[s] = res;
    // Every term of b − x + γΣwΣpx is bounded by abs_b + |x| + γΣwΣp|x|; with n terms the
    // computed sum is within γ_n of that magnitude (Higham §3.1), and the model's r_π itself
    // was summed from `terms` products.
    const double magnitude = (rhs_ones ? 1.0 : abs_r_[s]) + std::abs(x[s]) + g * abs_acc;
    const double allowance = 1.01 * terms_[s] * kUnit * magnitude;
    const double e = std::abs(res) + allowance;
    bound = std::isnan(e) ? kInfinity : std::max(bound, e);
  }
  return bound * (1.0 + 4.0 * kUnit);
}

std::optional<StateIndex> PolicySystem::first_nonterminating_state() const {
  if (gamma_ < 1.0) return std::nullopt;
  const StateIndex S = m_->num_states();
  const auto next = m_->next_states();
  const auto prob = m_->probabilities();
  // Reverse edges t -> s for every transition s -> t the policy can take.
  std::vector<std::size_t> start(static_cast<std::size_t>(S) + 1, 0);
  for (StateIndex s = 0; s < S; ++s)
    for (std::size_t i = offsets_[s]; i < offsets_[s + 1]; ++i)
      for (NonzeroIndex j = m_->nz_begin(rows_[i]); j < m_->nz_end(rows_[i]); ++j)
        if (prob[j] > 0.0) ++start[next[j] + 1];
  for (StateIndex s = 0; s < S; ++s) start[s + 1] += start[s];
  std::vector<StateIndex> pred(start[S]);
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (StateIndex s = 0; s < S; ++s)
      for (std::size_t i = offsets_[s]; i < offsets_[s + 1]; ++i)
        for (NonzeroIndex j = m_->nz_begin(rows_[i]); j < m_->nz_end(rows_[i]); ++j)
          if (prob[j] > 0.0) pred[fill[next[j]]++] = s;
  }
  std::vector<char> reaches(static_cast<std::size_t>(S), 0);
  std::vector<StateIndex> queue;
  queue.reserve(static_cast<std::size_t>(S));
  for (StateIndex s = 0; s < S; ++s)
    if (offsets_[s] == offsets_[s + 1]) {
      reaches[s] = 1;
      queue.push_back(s);
    }
  for (std::size_t q = 0; q < queue.size(); ++q)
    for (std::size_t e = start[queue[q]]; e < start[queue[q] + 1]; ++e)
      if (!reaches[pred[e]]) {
        reaches[pred[e]] = 1;
        queue.push_back(pred[e]);
      }
  for (StateIndex s = 0; s < S; ++s)
    if (!reaches[s]) return s;
  return std::nullopt;
}

}  // namespace mdp
