#include <catch2/catch.hpp>
#include <cmath>

#include "mdp/lab/svg_plot.hpp"

using namespace mdp::lab::plot;

TEST_CASE("nice ticks are 1-2-5 steps covering the range", "[apps][plot]") {
  CHECK(nice_ticks(0.0, 10.0, 5) == std::vector<double>{0, 2, 4, 6, 8, 10});
  CHECK(nice_ticks(-0.3, 0.9, 6) == std::vector<double>{-0.2, 0, 0.2, 0.4, 0.6, 0.8});
  const auto t = nice_ticks(13.0, 997.0, 5);
  CHECK(t.front() == 200.0);
  CHECK(t.back() == 800.0);
}

TEST_CASE("a line chart has one polyline and one band per series", "[apps][plot]") {
  Series a{"TD(0)", {1, 10, 100}, {0.5, 0.2, 0.05}, {0.4, 0.15, 0.04}, {0.6, 0.25, 0.06}};
  Series b{"MC <alpha>", {1, 10, 100}, {0.6, 0.3, std::nan("")}, {}, {}};
  Chart c;
  c.title = "RMS error";
  c.log_x = true;
  c.log_y = true;
  const std::string svg = line_chart(c, {a, b});
  auto count = [&](const std::string& what) {
    std::size_t n = 0;
    for (auto p = svg.find(what); p != std::string::npos; p = svg.find(what, p + 1)) ++n;
    return n;
  };
  CHECK(count("<polyline") == 2);
  CHECK(count("<polygon") == 1);
  CHECK(svg.find("MC &lt;alpha&gt;") != std::string::npos);  // legend text is escaped
  CHECK(svg.rfind("<svg xmlns", 0) == 0);
  CHECK(svg.find("nan") == std::string::npos);  // the NaN point is skipped, not printed
}

TEST_CASE("a heat map draws one cell per grid square", "[apps][plot]") {
  HeatMap m;
  m.rows = 2;
  m.cols = 3;
  m.values = {1, 2, 3, 4, std::nan(""), 6};
  m.labels = {"1", "2", "3", "4", "", "6 ↑"};
  m.kinds = {'S', '.', '.', '.', '#', 'G'};
  const std::string svg = heat_map(m);
  std::size_t rects = 0;
  for (auto p = svg.find("<rect"); p != std::string::npos; p = svg.find("<rect", p + 1)) ++rects;
  CHECK(rects == 6);
  CHECK(svg.find("6 ↑") != std::string::npos);
  CHECK(svg.find("fill=\"#555\"") != std::string::npos);  // the wall
}
