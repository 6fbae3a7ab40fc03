#pragma once
/// @file
/// The PETSc/MPI session of a distributed run, and the rule that keeps every rank in step when
/// one of them fails.

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace mdp::distributed {

/// PETSc (and MPI, if nobody started it) for the lifetime of the object: one per process.
///
/// `petsc_options` are PETSc's own command-line options (`-ksp_type gmres`, `-pc_type
/// bjacobi`, ...), inserted into PETSc's options database. PETSc's error handler is replaced by
/// one that records the message, so that a PETSc error becomes an `mdp::Error` instead of a
/// traceback on every rank.
class Session {
 public:
  /// Initialises PETSc with the given options. Throws `mdp::Error` if PETSc cannot start.
  explicit Session(const std::vector<std::string>& petsc_options);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  /// This process's rank in MPI_COMM_WORLD.
  int rank() const noexcept { return rank_; }
  /// The number of ranks.
  int size() const noexcept { return size_; }
  /// The options given that PETSc never looked up (a misspelt `-ksp_typo`, or a KSP option
  /// given to a method that solves no linear system).
  std::vector<std::string> unused_options() const;

 private:
  int rank_ = 0;
  int size_ = 1;
};

/// Runs `step` on every rank and then agrees on the outcome: if it threw on any rank, every
/// rank throws an `mdp::Error` with the message of the lowest failing rank (prefixed `rank N:`
/// when that is not rank 0), so that no rank is left waiting in a collective call for one that
/// gave up. `std::bad_alloc` becomes "out of memory". Collective over MPI_COMM_WORLD.
void collective(const std::function<void()>& step);

/// Collective: rank 0's `value` on every rank (what rank 0 alone decided, e.g. whether the
/// policy it read is stochastic).
bool broadcast_flag(bool value);

/// The environment variable that makes one rank fail to allocate (the failure tests): when
/// `MDPLAB_FAULT_ALLOC_RANK` holds this rank's number, the rank throws `std::bad_alloc` while
/// allocating its block of the model.
inline constexpr const char* kFaultAllocRankVariable = "MDPLAB_FAULT_ALLOC_RANK";

/// Collective: each rank's `mine` gathered on rank 0 in rank order (the global order of states,
/// since ranks own contiguous blocks); the other ranks get an empty vector. One `MPI_Gatherv`
/// when the total fits MPI's int counts; past `max_message` entries in all (2³¹ − 1 by default;
/// a test lowers it) each rank sends its entries in messages of at most that many.
std::vector<double> gather_values_to_root(
    const std::vector<double>& mine, std::int64_t max_message = std::numeric_limits<int>::max());

}  // namespace mdp::distributed
