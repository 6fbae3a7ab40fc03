#include "mdp/io/mdpb.hpp"

#include <cstring>
#include <fstream>
#include <limits>
#include <vector>

#include "mdp/model/error.hpp"

namespace mdp {

namespace {

// "MDPB" then format version 1 as a little-endian uint32, then a check of the byte order.
constexpr unsigned char kMagic[4] = {'M', 'D', 'P', 'B'};
constexpr std::uint32_t kVersion = 1;
constexpr std::uint32_t kByteOrder = 0x01020304;

std::int64_t pad8(std::int64_t x) {
  return (x + 7) / 8 * 8;
}

template <class T>
void put(std::vector<unsigned char>& h, std::size_t at, T x) {
  std::memcpy(h.data() + at, &x, sizeof x);
}

template <class T>
T get(const unsigned char* h, std::size_t at) {
  T x;
  std::memcpy(&x, h + at, sizeof x);
  return x;
}

// Header fields: magic 0, version 4, byte order 8, sense 12, S 16, A 24, R 32, NNZ 40,
// discount 48, has_start 56, state name bytes 64, action name bytes 72, model name bytes 80,
// reserved 88.
std::vector<unsigned char> header_bytes(const MdpbHeader& h) {
  std::vector<unsigned char> b(static_cast<std::size_t>(kMdpbHeaderBytes), 0);
  std::memcpy(b.data(), kMagic, 4);
  put(b, 4, kVersion);
  put(b, 8, kByteOrder);
  put(b, 12, h.sense);
  put(b, 16, h.states);
  put(b, 24, h.actions);
  put(b, 32, h.rows);
  put(b, 40, h.nonzeros);
  put(b, 48, h.discount);
  put(b, 56, h.has_start);
  put(b, 64, h.state_name_bytes);
  put(b, 72, h.action_name_bytes);
  put(b, 80, h.model_name_bytes);
  return b;
}

template <class T>
void write_array(std::ofstream& out, const T* data, std::size_t n) {
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(n * sizeof(T)));
  const auto bytes = static_cast<std::int64_t>(n * sizeof(T));
  static const char zeros[8] = {};
  out.write(zeros, pad8(bytes) - bytes);
}

}  // namespace

bool is_mdpb_path(const std::string& path) {
  return path.size() >= 5 && path.compare(path.size() - 5, 5, ".mdpb") == 0;
}

MdpbHeader parse_mdpb_header(const unsigned char* b, std::int64_t size, const std::string& path) {
  const auto fail = [&](const std::string& what) { throw ParseError(path, 0, what); };
  if (size < kMdpbHeaderBytes) fail("not an .mdpb file (shorter than its 96-byte header)");
  if (std::memcmp(b, kMagic, 4) != 0) fail("not an .mdpb file (no MDPB magic number)");
  if (get<std::uint32_t>(b, 8) != kByteOrder)
    fail(".mdpb file of the other byte order (files are little-endian)");
  if (get<std::uint32_t>(b, 4) != kVersion)
    fail(".mdpb format version " + std::to_string(get<std::uint32_t>(b, 4)) +
         ", this mdplab reads version 1");
  MdpbHeader h;
  h.sense = get<std::uint32_t>(b, 12);
  h.states = get<std::int64_t>(b, 16);
  h.actions = get<std::int64_t>(b, 24);
  h.rows = get<std::int64_t>(b, 32);
  h.nonzeros = get<std::int64_t>(b, 40);
  h.discount = get<double>(b, 48);
  h.has_start = get<std::int64_t>(b, 56);
  h.state_name_bytes = get<std::int64_t>(b, 64);
  h.action_name_bytes = get<std::int64_t>(b, 72);
  h.model_name_bytes = get<std::int64_t>(b, 80);
  constexpr std::int64_t max32 = std::numeric_limits<std::int32_t>::max();
  if (h.states < 0 || h.states > max32) fail("header: state count out of range");
  if (h.actions < 1 || h.actions > max32) fail("header: action count out of range");
  if (h.rows < 0 || h.nonzeros < 0 || h.nonzeros > (std::int64_t{1} << 50))
    fail("header: row or nonzero count out of range");
  if (h.sense > 1 || (h.has_start != 0 && h.has_start != 1))
    fail("header: bad sense or start flag");
  if (h.state_name_bytes < 0 || h.action_name_bytes < 0 || h.model_name_bytes < 0)
    fail("header: negative name size");
  if (!(h.discount > 0.0 && h.discount <= 1.0)) fail("header: discount outside (0, 1]");
  return h;
}

MdpbLayout mdpb_layout(const MdpbHeader& h) {
  MdpbLayout l{};
  std::int64_t at = kMdpbHeaderBytes;
  l.state_rows = at;
  at += 8 * (h.states + 1);
  l.row_action = at;
  at += pad8(4 * h.rows);
  l.row_nonzeros = at;
  at += 8 * (h.rows + 1);
  l.next_state = at;
  at += pad8(4 * h.nonzeros);
  l.probability = at;
  at += 8 * h.nonzeros;
  l.reward = at;
  at += 8 * h.nonzeros;
  l.start = at;
  at += h.has_start ? 8 * h.states : 0;
  l.state_name_offsets = at;
  at += 8 * (h.states + 1);
  l.action_name_offsets = at;
  at += 8 * (h.actions + 1);
  l.state_names = at;
  at += pad8(h.state_name_bytes);
  l.action_names = at;
  at += pad8(h.action_name_bytes);
  l.model_name = at;
  at += h.model_name_bytes;
  l.end = at;
  return l;
}

void write_mdpb(const Mdp& m, const std::string& path) {
  const MdpData& d = m.data();
  MdpbHeader h;
  h.states = m.num_states();
  h.actions = m.num_actions();
  h.rows = m.num_rows();
  h.nonzeros = m.num_nonzeros();
  h.discount = m.discount();
  h.has_start = d.start.empty() ? 0 : 1;
  h.sense = m.sense() == Sense::cost ? 1 : 0;
  std::vector<std::int64_t> state_offsets{0}, action_offsets{0};
  std::string state_chars, action_chars;
  for (const auto& n : d.state_names) {
    state_chars += n;
    state_offsets.push_back(static_cast<std::int64_t>(state_chars.size()));
  }
  for (const auto& n : d.action_names) {
    action_chars += n;
    action_offsets.push_back(static_cast<std::int64_t>(action_chars.size()));
  }
  h.state_name_bytes = static_cast<std::int64_t>(state_chars.size());
  h.action_name_bytes = static_cast<std::int64_t>(action_chars.size());
  h.model_name_bytes = static_cast<std::int64_t>(d.name.size());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw Error("cannot write " + path);
  const auto hb = header_bytes(h);
  out.write(reinterpret_cast<const char*>(hb.data()), static_cast<std::streamsize>(hb.size()));
  write_array(out, d.state_rows.data(), d.state_rows.size());
  write_array(out, d.row_action.data(), d.row_action.size());
  write_array(out, d.row_nonzeros.data(), d.row_nonzeros.size());
  write_array(out, d.next_state.data(), d.next_state.size());
  write_array(out, d.probability.data(), d.probability.size());
  write_array(out, d.reward.data(), d.reward.size());
  write_array(out, d.start.data(), d.start.size());
  write_array(out, state_offsets.data(), state_offsets.size());
  write_array(out, action_offsets.data(), action_offsets.size());
  write_array(out, state_chars.data(), state_chars.size());
  write_array(out, action_chars.data(), action_chars.size());
  out.write(d.name.data(), static_cast<std::streamsize>(d.name.size()));
  if (!out.flush()) throw Error("cannot write " + path + " (disk full?)");
}

Mdp read_mdpb(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw Error("cannot open " + path);
  const std::int64_t size = in.tellg();
  in.seekg(0);
  std::vector<unsigned char> hb(static_cast<std::size_t>(kMdpbHeaderBytes), 0);
  in.read(reinterpret_cast<char*>(hb.data()),
          static_cast<std::streamsize>(std::min(size, kMdpbHeaderBytes)));
  const MdpbHeader h = parse_mdpb_header(hb.data(), size, path);
  const MdpbLayout l = mdpb_layout(h);
  if (l.end != size)
    throw ParseError(path, 0,
                     "the file has " + std::to_string(size) + " bytes; its header describes " +
                         std::to_string(l.end) + " (truncated or not an .mdpb file)");
  const auto read = [&](std::int64_t at, void* to, std::int64_t bytes) {
    in.seekg(at);
    in.read(static_cast<char*>(to), static_cast<std::streamsize>(bytes));
    if (!in) throw ParseError(path, 0, "read error");
  };
  MdpData d;
  d.discount = h.discount;
  d.sense = h.sense ? Sense::cost : Sense::reward;
  d.state_rows.resize(static_cast<std::size_t>(h.states + 1));
  read(l.state_rows, d.state_rows.data(), 8 * (h.states + 1));
  d.row_action.resize(static_cast<std::size_t>(h.rows));
  read(l.row_action, d.row_action.data(), 4 * h.rows);
  d.row_nonzeros.resize(static_cast<std::size_t>(h.rows + 1));
  read(l.row_nonzeros, d.row_nonzeros.data(), 8 * (h.rows + 1));
  d.next_state.resize(static_cast<std::size_t>(h.nonzeros));
  read(l.next_state, d.next_state.data(), 4 * h.nonzeros);
  d.probability.resize(static_cast<std::size_t>(h.nonzeros));
  read(l.probability, d.probability.data(), 8 * h.nonzeros);
  d.reward.resize(static_cast<std::size_t>(h.nonzeros));
  read(l.reward, d.reward.data(), 8 * h.nonzeros);
  if (h.has_start) {
    d.start.resize(static_cast<std::size_t>(h.states));
    read(l.start, d.start.data(), 8 * h.states);
  }
  const auto names = [&](std::int64_t offsets_at, std::int64_t count, std::int64_t chars_at,
                         std::int64_t chars, std::vector<std::string>& out) {
    std::vector<std::int64_t> off(static_cast<std::size_t>(count + 1));
    read(offsets_at, off.data(), 8 * (count + 1));
    std::string text(static_cast<std::size_t>(chars), '\0');
    read(chars_at, text.data(), chars);
    if (off.front() != 0 || off.back() != chars)
      throw ParseError(path, 0, "name offsets do not cover the names");
    for (std::int64_t i = 0; i < count; ++i) {
      if (off[i + 1] < off[i]) throw ParseError(path, 0, "name offsets decrease");
      out.push_back(text.substr(static_cast<std::size_t>(off[i]),
                                static_cast<std::size_t>(off[i + 1] - off[i])));
    }
  };
  names(l.state_name_offsets, h.states, l.state_names, h.state_name_bytes, d.state_names);
  names(l.action_name_offsets, h.actions, l.action_names, h.action_name_bytes, d.action_names);
  d.name.resize(static_cast<std::size_t>(h.model_name_bytes));
  read(l.model_name, d.name.data(), h.model_name_bytes);
  // The offsets must be well formed before Mdp's validation indexes with them.
  if (d.state_rows.front() != 0 || d.state_rows.back() != h.rows || d.row_nonzeros.front() != 0 ||
      d.row_nonzeros.back() != h.nonzeros)
    throw ParseError(path, 0, "row or nonzero offsets do not cover the arrays");
  for (std::size_t s = 0; s + 1 < d.state_rows.size(); ++s)
    if (d.state_rows[s + 1] < d.state_rows[s]) throw ParseError(path, 0, "row offsets decrease");
  for (std::size_t k = 0; k + 1 < d.row_nonzeros.size(); ++k)
    if (d.row_nonzeros[k + 1] < d.row_nonzeros[k])
      throw ParseError(path, 0, "nonzero offsets decrease");
  return Mdp(std::move(d));
}

}  // namespace mdp
