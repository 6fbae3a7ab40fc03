#pragma once
/// @file
/// The binary model format `.mdpb`: a fixed header, then the raw arrays of `MdpData` in one
/// file, so that a reader can seek to any block of states (docs/model.md, "Binary format").
/// The distributed backend reads it in parallel, each rank only its rows
/// (mdp/distributed/mdpb_parallel.hpp); this is the serial reader and writer.

#include <cstdint>
#include <string>

#include "mdp/model/mdp.hpp"

namespace mdp {

/// The header of an `.mdpb` file: 96 bytes, little-endian, as laid out here.
struct MdpbHeader {
  std::int64_t states = 0;             ///< S
  std::int64_t actions = 0;            ///< A (names)
  std::int64_t rows = 0;               ///< R
  std::int64_t nonzeros = 0;           ///< NNZ
  double discount = 1.0;               ///< γ
  std::int64_t has_start = 0;          ///< 1 when a start distribution (S doubles) follows
  std::int64_t state_name_bytes = 0;   ///< total bytes of the state names
  std::int64_t action_name_bytes = 0;  ///< total bytes of the action names
  std::int64_t model_name_bytes = 0;   ///< bytes of the model's name
  std::uint32_t sense = 0;             ///< 0 rewards, 1 costs
};

/// The byte offset of each array of an `.mdpb` file, computed from its header.
struct MdpbLayout {
  std::int64_t state_rows;           ///< int64[S+1]
  std::int64_t row_action;           ///< int32[R], padded to 8 bytes
  std::int64_t row_nonzeros;         ///< int64[R+1]
  std::int64_t next_state;           ///< int32[NNZ], padded to 8 bytes
  std::int64_t probability;          ///< double[NNZ]
  std::int64_t reward;               ///< double[NNZ]
  std::int64_t start;                ///< double[S] if has_start
  std::int64_t state_name_offsets;   ///< int64[S+1] into the state name bytes
  std::int64_t action_name_offsets;  ///< int64[A+1] into the action name bytes
  std::int64_t state_names;          ///< the state names, concatenated (padded to 8)
  std::int64_t action_names;         ///< the action names, concatenated (padded to 8)
  std::int64_t model_name;           ///< the model's name
  std::int64_t end;                  ///< the file size
};

/// The size of the header in bytes.
inline constexpr std::int64_t kMdpbHeaderBytes = 96;

/// Parses and checks a header (magic, version, sizes that fit the index types); throws
/// `ParseError` naming `path`.
MdpbHeader parse_mdpb_header(const unsigned char* bytes, std::int64_t size,
                             const std::string& path);

/// The layout of a file with header `h`.
MdpbLayout mdpb_layout(const MdpbHeader& h);

/// Writes `m` to `path` as `.mdpb`. Throws `Error` if the file cannot be written.
void write_mdpb(const Mdp& m, const std::string& path);

/// Reads an `.mdpb` file (the model is validated as every model is). Throws `ParseError` for a
/// file that is not `.mdpb`, is truncated, or whose arrays are inconsistent.
Mdp read_mdpb(const std::string& path);

/// True when `path` ends in `.mdpb`.
bool is_mdpb_path(const std::string& path);

}  // namespace mdp
