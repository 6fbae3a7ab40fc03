// The terminal renderer of grid problems, without the binary: glyphs, ties, colour, locale.

#include <catch2/catch.hpp>
#include <cstdlib>
#include <string>

#include "mdp/lab/render.hpp"
#include "mdp/problems/registry.hpp"

using namespace mdp::lab;

namespace {

// Every action of every non-terminal state counted as optimal.
std::vector<std::vector<mdp::RowIndex>> all_rows(const mdp::Mdp& m) {
  std::vector<std::vector<mdp::RowIndex>> out(static_cast<std::size_t>(m.num_states()));
  for (mdp::StateIndex s = 0; s < m.num_states(); ++s)
    for (auto k = m.row_begin(s); k < m.row_end(s); ++k) out[s].push_back(k);
  return out;
}

}  // namespace

TEST_CASE("the locale decides between UTF-8 and ASCII", "[apps][render]") {
  unsetenv("LC_ALL");
  unsetenv("LC_CTYPE");
  unsetenv("LANG");
  CHECK_FALSE(locale_is_utf8());  // nothing set: the C locale
  setenv("LANG", "en_GB.UTF-8", 1);
  CHECK(locale_is_utf8());
  setenv("LC_CTYPE", "C", 1);  // LC_CTYPE wins over LANG
  CHECK_FALSE(locale_is_utf8());
  setenv("LC_ALL", "de_DE.utf8", 1);  // LC_ALL wins over both
  CHECK(locale_is_utf8());
  unsetenv("LC_ALL");
  unsetenv("LC_CTYPE");
  unsetenv("LANG");
}

TEST_CASE("render_grid draws ties, walls, terminals and heat colours", "[apps][render]") {
  const auto p = mdp::problems::make_problem("gridworld:map=dyna-maze");
  const mdp::Mdp& m = p.mdp;
  std::vector<double> v(static_cast<std::size_t>(m.num_states()));
  for (mdp::StateIndex s = 0; s < m.num_states(); ++s) v[s] = 0.01 * s;
  const auto optimal = all_rows(m);

  const std::string plain = render_grid(m, *p.grid, v, optimal, RenderStyle{true, false});
  CHECK(plain.find("\033[") == std::string::npos);
  CHECK(plain.find("S↑→↓←") != std::string::npos);  // every action tied at the start
  CHECK(plain.find("███") != std::string::npos);
  CHECK(plain.find("G goal") != std::string::npos);
  CHECK(plain.find("0.000") != std::string::npos);  // values below 1: three decimals

  const std::string ascii = render_grid(m, *p.grid, v, optimal, RenderStyle{false, false});
  CHECK(ascii.find("S^>v<") != std::string::npos);
  for (unsigned char ch : ascii) REQUIRE(ch < 0x80);

  const std::string colour = render_grid(m, *p.grid, v, optimal, RenderStyle{true, true});
  CHECK(colour.find("\033[48;5;") != std::string::npos);
  CHECK(colour.find("\033[0m") != std::string::npos);
}

TEST_CASE("render_grid uses compass points for king's moves in ASCII", "[apps][render]") {
  const auto p = mdp::problems::make_problem("windy-gridworld:king=true,stay=true");
  const mdp::Mdp& m = p.mdp;
  const std::vector<double> v(static_cast<std::size_t>(m.num_states()), -1.0);
  const auto optimal = all_rows(m);
  const std::string ascii = render_grid(m, *p.grid, v, optimal, RenderStyle{false, false});
  CHECK(ascii.find("N,NE,E,SE,S,SW,W,NW,o") != std::string::npos);
  CHECK(ascii.find("wind") != std::string::npos);
  const std::string utf8 = render_grid(m, *p.grid, v, optimal, RenderStyle{true, false});
  CHECK(utf8.find("↑↗→↘↓↙←↖•") != std::string::npos);
}

TEST_CASE("render_grid labels actions that are not moves", "[apps][render]") {
  const auto p = mdp::problems::make_problem("blackjack");
  const mdp::Mdp& m = p.mdp;
  const std::vector<double> v(static_cast<std::size_t>(m.num_states()), 0.0);
  const std::string out = render_grid(m, *p.grid, v, all_rows(m), RenderStyle{true, false});
  CHECK(out.find("soft 21") != std::string::npos);
  CHECK(out.find("H/S") != std::string::npos);
  CHECK(out.find("dealer showing") != std::string::npos);
}
