#pragma once
/// @file
/// Internal to lib/mdp/distributed: gathering each rank's entries on rank 0.

#include <mpi.h>
#include <petscsys.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

namespace mdp::distributed::detail {

/// Collective: each rank's `mine` gathered on rank 0 in rank order (the global order of states
/// or rows, since ranks own contiguous blocks); the other ranks get an empty vector.
///
/// MPI's counts and displacements are `int`. When the gathered total fits (≤ `limit`, 2³¹ − 1
/// unless a test lowers it) one `MPI_Gatherv` moves everything; past it — a value vector of
/// more than 2³¹ states — each rank sends its entries to rank 0 in messages of at most `limit`
/// entries, in rank order, so that no count or offset overflows. The counts themselves are
/// gathered as 64-bit integers either way.
template <class T>
std::vector<T> gather_to_root(const std::vector<T>& mine, MPI_Datatype type,
                              std::int64_t limit = std::numeric_limits<int>::max()) {
  limit = std::clamp<std::int64_t>(limit, 1, std::numeric_limits<int>::max());
  int rank = 0, size = 1;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  const auto n = static_cast<std::int64_t>(mine.size());
  std::vector<std::int64_t> counts(static_cast<std::size_t>(size));
  MPI_Gather(&n, 1, MPI_INT64_T, counts.data(), 1, MPI_INT64_T, 0, PETSC_COMM_WORLD);
  std::int64_t total = 0;
  for (const std::int64_t c : counts) total += c;
  int fits = total <= limit ? 1 : 0;  // decided on rank 0, where the counts are
  MPI_Bcast(&fits, 1, MPI_INT, 0, PETSC_COMM_WORLD);
  std::vector<T> all;
  if (rank == 0) all.resize(static_cast<std::size_t>(total));
  if (fits) {
    std::vector<int> icounts(static_cast<std::size_t>(size)),
        offsets(static_cast<std::size_t>(size));
    int at = 0;
    for (std::size_t r = 0; r < counts.size(); ++r) {
      icounts[r] = static_cast<int>(counts[r]);
      offsets[r] = at;
      at += icounts[r];
    }
    MPI_Gatherv(mine.data(), static_cast<int>(n), type, all.data(), icounts.data(), offsets.data(),
                type, 0, PETSC_COMM_WORLD);
    return all;
  }
  constexpr int kTag = 7301;
  if (rank == 0) {
    std::copy(mine.begin(), mine.end(), all.begin());
    std::int64_t at = n;
    for (int r = 1; r < size; ++r) {
      const std::int64_t c = counts[static_cast<std::size_t>(r)];
      for (std::int64_t done = 0; done < c;) {
        const int k = static_cast<int>(std::min(limit, c - done));
        MPI_Recv(all.data() + at + done, k, type, r, kTag, PETSC_COMM_WORLD, MPI_STATUS_IGNORE);
        done += k;
      }
      at += c;
    }
  } else {
    for (std::int64_t done = 0; done < n;) {
      const int k = static_cast<int>(std::min(limit, n - done));
      MPI_Send(mine.data() + done, k, type, 0, kTag, PETSC_COMM_WORLD);
      done += k;
    }
  }
  return all;
}

}  // namespace mdp::distributed::detail
