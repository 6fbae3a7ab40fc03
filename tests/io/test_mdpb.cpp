// The binary model format: a model written and read back is the same model, array for array,
// and a damaged file is refused with a message naming it.

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "mdp/io/mdpb.hpp"
#include "mdp/model/builder.hpp"
#include "mdp/model/error.hpp"

namespace {

mdp::Mdp mdpb_test_model() {
  mdp::MdpBuilder b;
  b.add_state("start");
  b.add_state("middle state");
  b.add_state("end");
  const auto go = b.add_action("go");
  const auto wait = b.add_action("wait");
  b.add_transition(0, go, 1, 0.25, -1.5);
  b.add_transition(0, go, 2, 0.75, 2.0);
  b.add_transition(1, wait, 1, 1.0, 0.125);
  b.set_terminal(2);
  b.set_discount(0.95);
  b.set_sense(mdp::Sense::cost);
  b.set_start({0.5, 0.5, 0.0});
  return b.build();
}

std::string mdpb_temp(const char* name) {
  return (std::filesystem::temp_directory_path() / name).string();
}

}  // namespace

TEST_CASE("mdpb: a model round-trips through the binary format") {
  const mdp::Mdp m = mdpb_test_model();
  const std::string path = mdpb_temp("mdplab_roundtrip_test.mdpb");
  mdp::write_mdpb(m, path);
  const mdp::Mdp r = mdp::read_mdpb(path);
  const mdp::MdpData &a = m.data(), &b = r.data();
  CHECK(b.state_names == a.state_names);
  CHECK(b.action_names == a.action_names);
  CHECK(b.state_rows == a.state_rows);
  CHECK(b.row_action == a.row_action);
  CHECK(b.row_nonzeros == a.row_nonzeros);
  CHECK(b.next_state == a.next_state);
  CHECK(b.probability == a.probability);
  CHECK(b.reward == a.reward);
  CHECK(b.discount == a.discount);
  CHECK(b.sense == a.sense);
  CHECK(b.start == a.start);
  CHECK(b.name == a.name);
  // The file is exactly the header plus the arrays of the layout.
  CHECK(static_cast<std::int64_t>(std::filesystem::file_size(path)) ==
        mdp::mdpb_layout(mdp::parse_mdpb_header(
                             [&] {
                               static unsigned char h[96];
                               std::ifstream in(path, std::ios::binary);
                               in.read(reinterpret_cast<char*>(h), 96);
                               return h;
                             }(),
                             96, path))
            .end);
  std::remove(path.c_str());
}

TEST_CASE("mdpb: a truncated or foreign file is refused, naming it") {
  const std::string path = mdpb_temp("mdplab_truncated_test.mdpb");
  mdp::write_mdpb(mdpb_test_model(), path);
  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, size - 3);
  CHECK_THROWS_WITH(mdp::read_mdpb(path), Catch::Contains(path) && Catch::Contains("truncated"));
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << "(this is a Cassandra file, not a binary one)\n discount: 0.9 ...........";
    out << std::string(100, ' ');
  }
  CHECK_THROWS_AS(mdp::read_mdpb(path), mdp::ParseError);
  CHECK_THROWS_WITH(mdp::read_mdpb(path), Catch::Contains("magic"));
  std::remove(path.c_str());
}
