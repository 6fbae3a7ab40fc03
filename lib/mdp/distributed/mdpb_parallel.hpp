#pragma once
/// @file
/// The parallel reader of `.mdpb` files (mdp/io/mdpb.hpp): with MPI-IO, each rank reads the
/// header, a share of the offsets to find the partition, and then only its own rows.

#include <string>

#include "mdp/distributed/block.hpp"

namespace mdp::distributed {

/// Collective: reads this rank's block of the `.mdpb` file `path`, for the same partition
/// `balance_by_nonzeros` gives (so the blocks equal those `scatter_model` sends). Rank r reads
/// about 1/N of the state and row offsets to locate the partition, then its own rows — no rank
/// ever holds the whole model. Throws `ParseError` (the same on every rank) for a malformed
/// file; a block that fails validation is reported through `collective` (session.hpp).
StateBlock read_mdpb_block(const std::string& path, double row_sum_tolerance = 1e-9);

}  // namespace mdp::distributed
