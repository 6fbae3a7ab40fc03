#include "mdp/env/mdp_environment.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <new>

#include "mdp/model/error.hpp"
#include "mdp/util/huge_pages.hpp"

namespace mdp {

namespace {
// Nonzeros from which the tables are built on several threads (below, a thread team costs
// more than it saves).
constexpr NonzeroIndex kParallelBuild = NonzeroIndex{1} << 17;
}  // namespace

void MdpSampler::FreeSlots::operator()(Slot* p) const noexcept {
  std::free(p);
}

MdpSampler::MdpSampler(const Mdp& m) : m_(&m) {
  const StateIndex S = m.num_states();
  if (m.num_terminal_states() == S)
    throw InvalidArgument("the model '" + m.name() +
                          "' has no non-terminal state: there is nothing to learn");

  // Per-row alias tables, packed with both candidate outcomes of each column.
  {
    const std::size_t n = std::max<std::size_t>(1, static_cast<std::size_t>(m.num_nonzeros()));
    const std::size_t bytes = n * sizeof(Slot);
    void* p = nullptr;
    if (bytes >= 2 * kHugePageBytes) {
      p = allocate_huge_pages(bytes);
    } else {
      p = std::aligned_alloc(alignof(Slot),
                             (bytes + alignof(Slot) - 1) / alignof(Slot) * alignof(Slot));
      if (!p) throw std::bad_alloc();
    }
    slots_.reset(static_cast<Slot*>(p));
  }
  const auto next = m.next_states();
  const auto prob = m.probabilities();
  const auto rew = m.rewards();
  auto code = [&](StateIndex s) { return m.is_terminal(s) ? ~s : s; };
  // Each row's table depends on that row alone, so the rows are built in parallel (on the
  // caller's OpenMP threads) and the tables are the same for any thread count.
  const RowIndex R = m.num_rows();
  std::exception_ptr failure;
#pragma omp parallel if (m.num_nonzeros() >= kParallelBuild)
  {
    std::vector<AliasColumn> cols;
    std::vector<double> q;
    std::vector<std::uint32_t> idx;
#pragma omp for schedule(static)
    for (RowIndex k = 0; k < R; ++k) {
      const NonzeroIndex b = m.nz_begin(k), e = m.nz_end(k);
      const auto n = static_cast<std::size_t>(e - b);
      cols.resize(n);
      try {
        build_alias_columns(prob.subspan(static_cast<std::size_t>(b), n), cols, q, idx);
      } catch (...) {
        // Cannot happen for a validated model, but no exception may leave the parallel region.
#pragma omp critical(mdp_sampler_failure)
        if (!failure) failure = std::current_exception();
        continue;
      }
      for (std::size_t j = 0; j < n; ++j) {
        const auto self = static_cast<std::size_t>(b) + j;
        const auto alias = static_cast<std::size_t>(b) + cols[j].alias;
        slots_[self] =
            Slot{cols[j].threshold, {code(next[self]), code(next[alias])}, {rew[self], rew[alias]}};
      }
    }
  }
  if (failure) std::rethrow_exception(failure);

  action_offsets_ = std::make_shared<const std::vector<std::int64_t>>(m.state_rows().begin(),
                                                                      m.state_rows().end());

  // The start distribution.
  start_.assign(static_cast<std::size_t>(S), 0.0);
  const auto& given = m.start_distribution();
  double mass = 0.0, dropped = 0.0;
  if (!given.empty()) {
    for (StateIndex s = 0; s < S; ++s) {
      if (m.is_terminal(s))
        dropped += given[s];
      else
        start_[s] = given[s], mass += given[s];
    }
    if (!(mass > 0.0))
      throw InvalidArgument("the start distribution of '" + m.name() +
                            "' lies on terminal states only: an episode could not begin");
    if (dropped > 0.0)
      start_note_ = "the start distribution's mass on terminal states (" + std::to_string(dropped) +
                    ") was dropped and the rest renormalised";
  } else {
    for (StateIndex s = 0; s < S; ++s)
      if (!m.is_terminal(s)) start_[s] = 1.0, mass += 1.0;
    start_note_ =
        "the model has no start distribution: episodes start uniformly at random in "
        "one of its non-terminal states";
  }
  std::vector<double> w;
  for (StateIndex s = 0; s < S; ++s) {
    start_[s] /= mass;
    if (start_[s] > 0.0) start_states_.push_back(s), w.push_back(start_[s]);
  }
  start_table_ = AliasTable(w);
}

double MdpSampler::slot_probability(RowIndex k, NonzeroIndex i) const noexcept {
  const NonzeroIndex b = m_->nz_begin(k), e = m_->nz_end(k);
  const double n = static_cast<double>(e - b);
  if (e - b == 1) return 1.0;
  double p = 0.0;
  for (NonzeroIndex j = b; j < e; ++j) {
    const Slot& s = slots_[static_cast<std::size_t>(j)];
    const double keep = std::ldexp(static_cast<double>(s.threshold), -64);
    // Outcomes are identified by their successor state (unique within a row).
    auto target = m_->next_states()[static_cast<std::size_t>(b + i)];
    auto decode = [](StateIndex c) { return c < 0 ? ~c : c; };
    if (decode(s.next[0]) == target) p += keep;
    if (decode(s.next[1]) == target) p += 1.0 - keep;
  }
  return p / n;
}

MdpEnvironment::MdpEnvironment(std::shared_ptr<const MdpSampler> sampler,
                               std::int64_t max_episode_steps)
    : sampler_(std::move(sampler)), m_(&sampler_->model()) {
  set_max_episode_steps(max_episode_steps);
}

MdpEnvironment::MdpEnvironment(const Mdp& m, std::int64_t max_episode_steps)
    : MdpEnvironment(std::make_shared<const MdpSampler>(m), max_episode_steps) {}

void MdpEnvironment::set_max_episode_steps(std::int64_t limit) {
  if (limit < 0)
    throw InvalidArgument("the episode step limit must be 0 (none) or positive, got " +
                          std::to_string(limit));
  limit_ = limit;
}

StateIndex MdpEnvironment::reset_to(StateIndex s, Rng& /*rng*/) {
  if (s < 0 || s >= m_->num_states())
    throw InvalidArgument("reset_to: state index " + std::to_string(s) + " is out of range");
  if (m_->is_terminal(s))
    throw InvalidArgument("reset_to: state '" + m_->state_name(s) +
                          "' is terminal; an episode cannot start there");
  t_ = 0;
  return s_ = s;
}

std::unique_ptr<Environment> MdpEnvironment::clone() const {
  return std::make_unique<MdpEnvironment>(sampler_, limit_);
}

}  // namespace mdp
