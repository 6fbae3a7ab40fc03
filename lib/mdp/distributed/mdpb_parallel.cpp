#include "mdp/distributed/mdpb_parallel.hpp"

#include <mpi.h>
#include <petscsys.h>

#include <algorithm>
#include <vector>

#include "mdp/distributed/session.hpp"
#include "mdp/io/mdpb.hpp"
#include "mdp/model/error.hpp"

namespace mdp::distributed {

namespace {

// An open MPI file, closed with the object.
struct MpiFile {
  MPI_File f = MPI_FILE_NULL;
  ~MpiFile() {
    if (f != MPI_FILE_NULL) MPI_File_close(&f);
  }
};

// Reads `count` items of T at byte `at`, in pieces of at most 1 GiB (MPI counts are ints).
template <class T>
void read_at(MPI_File f, std::int64_t at, T* to, std::int64_t count, const std::string& path) {
  auto* bytes = reinterpret_cast<char*>(to);
  std::int64_t left = count * static_cast<std::int64_t>(sizeof(T));
  constexpr std::int64_t piece = std::int64_t{1} << 30;
  while (left > 0) {
    const int n = static_cast<int>(std::min(left, piece));
    MPI_Status status;
    if (MPI_File_read_at(f, at, bytes, n, MPI_CHAR, &status) != MPI_SUCCESS)
      throw ParseError(path, 0, "MPI-IO read error");
    int got = 0;
    MPI_Get_count(&status, MPI_CHAR, &got);
    if (got != n) throw ParseError(path, 0, "truncated file");
    at += n;
    bytes += n;
    left -= n;
  }
}

template <class T>
std::vector<T> read_vector(MPI_File f, std::int64_t at, std::int64_t count,
                           const std::string& path) {
  std::vector<T> v(static_cast<std::size_t>(std::max<std::int64_t>(count, 0)));
  read_at(f, at, v.data(), count, path);
  return v;
}

}  // namespace

StateBlock read_mdpb_block(const std::string& path, double row_sum_tolerance) {
  int rank = 0, size = 1;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  MpiFile file;
  // Every rank opens the file and reads the header itself, so a malformed header gives the
  // same error on every rank.
  int opened =
      MPI_File_open(PETSC_COMM_WORLD, path.c_str(), MPI_MODE_RDONLY, MPI_INFO_NULL, &file.f);
  if (opened != MPI_SUCCESS) {
    file.f = MPI_FILE_NULL;
    throw Error("cannot open " + path);
  }
  MPI_Offset file_size = 0;
  MPI_File_get_size(file.f, &file_size);
  std::vector<unsigned char> hb(static_cast<std::size_t>(kMdpbHeaderBytes), 0);
  if (file_size >= kMdpbHeaderBytes) read_at(file.f, 0, hb.data(), kMdpbHeaderBytes, path);
  const MdpbHeader h = parse_mdpb_header(hb.data(), file_size, path);
  const MdpbLayout l = mdpb_layout(h);
  if (l.end != file_size)
    throw ParseError(path, 0,
                     "the file has " + std::to_string(file_size) + " bytes; its header describes " +
                         std::to_string(l.end) + " (truncated or not an .mdpb file)");
  const std::int64_t S = h.states;
  StateBlock b;
  const std::int64_t a = S * rank / size, c = S * (rank + 1) / size;
  std::vector<std::int64_t> nz_at;  // row_nonzeros[state_rows[s]] for s in [a, c)
  std::vector<std::int64_t> partition;
  collective([&] {
    // 1. The partition. State s weighs nz(s) + 1, so the weight before s is
    //    W(s) = row_nonzeros[state_rows[s]] + s; block p starts at the first s with
    //    W(s) ≥ p·(NNZ + S)/N (balance_by_nonzeros). Rank r scans states [a, c) of an even split.
    const auto rows = read_vector<std::int64_t>(file.f, l.state_rows + 8 * a, c - a + 1, path);
    for (std::size_t i = 0; i + 1 < rows.size(); ++i)
      if (rows[i + 1] < rows[i] || rows[i] < 0 || rows[i + 1] > h.rows)
        throw ParseError(path, 0,
                         "row offsets out of order near state " +
                             std::to_string(a + static_cast<std::int64_t>(i)));
    if (c > a) {
      const auto nz = read_vector<std::int64_t>(file.f, l.row_nonzeros + 8 * rows.front(),
                                                rows.back() - rows.front() + 1, path);
      for (std::int64_t s = a; s < c; ++s) nz_at.push_back(nz[rows[s - a] - rows.front()]);
    }
  });
  {
    const double total = static_cast<double>(h.nonzeros) + static_cast<double>(S);
    std::vector<std::int64_t> first(static_cast<std::size_t>(size) + 1, S);
    first[0] = 0;
    std::size_t i = 0;
    for (int p = 1; p < size; ++p) {
      const double target = total * p / size;
      while (i < nz_at.size() &&
             static_cast<double>(nz_at[i] + a + static_cast<std::int64_t>(i)) < target)
        ++i;
      if (i < nz_at.size()) first[static_cast<std::size_t>(p)] = a + static_cast<std::int64_t>(i);
    }
    MPI_Allreduce(MPI_IN_PLACE, first.data(), size + 1, MPI_INT64_T, MPI_MIN, PETSC_COMM_WORLD);
    // The targets grow with p, so a later block never starts before an earlier one.
    for (int p = size - 1; p >= 1; --p)
      first[static_cast<std::size_t>(p)] =
          std::min(first[static_cast<std::size_t>(p)], first[static_cast<std::size_t>(p) + 1]);
    partition = first;
  }
  collective([&] {
    const std::vector<std::int64_t>& first = partition;
    // 2. This rank's rows only.
    const std::int64_t s0 = first[static_cast<std::size_t>(rank)],
                       s1 = first[static_cast<std::size_t>(rank) + 1];
    auto state_rows = read_vector<std::int64_t>(file.f, l.state_rows + 8 * s0, s1 - s0 + 1, path);
    const std::int64_t r0 = state_rows.front(), r1 = state_rows.back();
    if (r0 < 0 || r1 < r0 || r1 > h.rows) throw ParseError(path, 0, "row offsets out of range");
    auto row_nz = read_vector<std::int64_t>(file.f, l.row_nonzeros + 8 * r0, r1 - r0 + 1, path);
    const std::int64_t z0 = row_nz.front(), z1 = row_nz.back();
    if (z0 < 0 || z1 < z0 || z1 > h.nonzeros)
      throw ParseError(path, 0, "nonzero offsets out of range");
    b.global_states = static_cast<StateIndex>(S);
    b.global_rows = h.rows;
    b.global_nonzeros = h.nonzeros;
    b.first_state = static_cast<StateIndex>(s0);
    b.first_row = r0;
    for (auto& x : state_rows) x -= r0;
    for (auto& x : row_nz) x -= z0;
    b.state_rows = std::move(state_rows);
    b.row_nonzeros = std::move(row_nz);
    b.row_action = read_vector<ActionIndex>(file.f, l.row_action + 4 * r0, r1 - r0, path);
    b.next_state = read_vector<StateIndex>(file.f, l.next_state + 4 * z0, z1 - z0, path);
    b.probability = read_vector<double>(file.f, l.probability + 8 * z0, z1 - z0, path);
    b.reward = read_vector<double>(file.f, l.reward + 8 * z0, z1 - z0, path);
    const auto name_off =
        read_vector<std::int64_t>(file.f, l.state_name_offsets + 8 * s0, s1 - s0 + 1, path);
    if (name_off.front() < 0 || name_off.back() < name_off.front() ||
        name_off.back() > h.state_name_bytes)
      throw ParseError(path, 0, "state name offsets out of range");
    const auto chars = read_vector<char>(file.f, l.state_names + name_off.front(),
                                         name_off.back() - name_off.front(), path);
    for (std::size_t k = 0; k + 1 < name_off.size(); ++k) {
      if (name_off[k + 1] < name_off[k]) throw ParseError(path, 0, "state name offsets decrease");
      b.state_names.emplace_back(chars.data() + (name_off[k] - name_off.front()),
                                 static_cast<std::size_t>(name_off[k + 1] - name_off[k]));
    }
    const auto action_off =
        read_vector<std::int64_t>(file.f, l.action_name_offsets, h.actions + 1, path);
    const auto action_chars = read_vector<char>(file.f, l.action_names, h.action_name_bytes, path);
    if (action_off.front() != 0 || action_off.back() != h.action_name_bytes)
      throw ParseError(path, 0, "action name offsets do not cover the names");
    for (std::size_t k = 0; k + 1 < action_off.size(); ++k) {
      if (action_off[k + 1] < action_off[k])
        throw ParseError(path, 0, "action name offsets decrease");
      b.action_names.emplace_back(action_chars.data() + action_off[k],
                                  static_cast<std::size_t>(action_off[k + 1] - action_off[k]));
    }
    const auto name = read_vector<char>(file.f, l.model_name, h.model_name_bytes, path);
    b.name.assign(name.begin(), name.end());
    b.discount = h.discount;
    b.sense = h.sense ? Sense::cost : Sense::reward;
    validate_block(b, row_sum_tolerance);
  });
  return b;
}

}  // namespace mdp::distributed
