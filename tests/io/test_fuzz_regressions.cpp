// Every input in tests/data/fuzz-regressions is either read and round-trips exactly, or is
// refused with an mdp::Error — never a crash (the property scripts/fuzz.sh checks).

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mdp/io/cassandra.hpp"
#include "mdp/model/error.hpp"
#include "support/shared_data.hpp"

TEST_CASE("fuzz regressions are read or refused cleanly", "[io][cassandra][fuzz]") {
  int files = 0, read = 0;
  for (const auto& e :
       std::filesystem::directory_iterator(mdptest::test_data_dir() / "fuzz-regressions")) {
    if (e.path().extension() == ".md") continue;
    ++files;
    INFO(e.path().filename().string());
    std::optional<mdp::CassandraModel> m;
    try {
      m.emplace(mdp::read_cassandra_file(e.path().string()));
    } catch (const mdp::Error& err) {
      CHECK(std::string(err.what()).find(e.path().string()) == 0);  // the message names the file
      continue;
    }
    ++read;
    std::ostringstream out;
    mdp::write_cassandra(out, m->mdp);
    std::istringstream in(out.str());
    const auto back = mdp::read_cassandra(in, "rewritten");
    CHECK(back.mdp.data().probability == m->mdp.data().probability);
    CHECK(back.mdp.data().reward == m->mdp.data().reward);
    CHECK(back.mdp.data().state_names == m->mdp.data().state_names);
    CHECK(back.mdp.data().start == m->mdp.data().start);
    CHECK(back.mdp.data().discount == m->mdp.data().discount);
  }
  CHECK(files >= 5);
  // subnormal-underflow, very-long-name and one-state-start-round-trip (a numbered one-state
  // model, whose start the writer once wrote as `start: 0`) are valid.
  CHECK(read >= 3);
}
