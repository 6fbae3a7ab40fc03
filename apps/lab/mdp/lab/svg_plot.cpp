#include "mdp/lab/svg_plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace mdp::lab::plot {

namespace {

// Tableau 10: distinguishable, and readable by most colour-blind viewers.
const char* const kPalette[] = {"#4e79a7", "#f28e2b", "#e15759", "#76b7b2", "#59a14f",
                                "#edc948", "#b07aa1", "#ff9da7", "#9c755f", "#bab0ac"};

std::string tick_label(double v) {
  if (v == 0.0) return "0";
  const double a = std::abs(v);
  if (a >= 1e5 || a < 1e-3) return fmt::format("{:.0e}", v);
  return fmt::format("{:g}", v);
}

struct Scale {
  double lo, hi;
  double px_lo, px_hi;
  bool log;
  double operator()(double v) const {
    const double t = log ? (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo))
                         : (v - lo) / (hi - lo);
    return px_lo + t * (px_hi - px_lo);
  }
};

bool usable(double v, bool log) {
  return std::isfinite(v) && (!log || v > 0.0);
}

void range_of(const std::vector<Series>& series, bool x_axis, bool log, double& lo, double& hi) {
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  for (const auto& s : series) {
    const auto& main = x_axis ? s.x : s.y;
    for (double v : main)
      if (usable(v, log)) lo = std::min(lo, v), hi = std::max(hi, v);
    if (!x_axis) {
      for (double v : s.lo)
        if (usable(v, log)) lo = std::min(lo, v);
      for (double v : s.hi)
        if (usable(v, log)) hi = std::max(hi, v);
    }
  }
  if (!std::isfinite(lo)) lo = log ? 1.0 : 0.0, hi = log ? 10.0 : 1.0;
  if (lo == hi) {
    if (log)
      lo /= 10.0, hi *= 10.0;
    else
      lo -= 1.0, hi += 1.0;
  }
}

std::vector<double> log_ticks(double lo, double hi) {
  std::vector<double> t;
  for (double p = std::pow(10.0, std::floor(std::log10(lo))); p <= hi * 1.0001; p *= 10.0)
    if (p >= lo * 0.9999) t.push_back(p);
  if (t.size() < 2) t = {lo, hi};
  return t;
}

}  // namespace

std::string escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  const double span = hi - lo;
  if (!(span > 0.0)) return {lo};
  const double raw = span / std::max(1, target);
  const int e = static_cast<int>(std::floor(std::log10(raw)));
  double m = 10.0;
  for (double cand : {1.0, 2.0, 5.0, 10.0})
    if (cand * std::pow(10.0, e) >= raw) {
      m = cand;
      break;
    }
  // Tick k is k * m * 10^e, computed as an integer over a power of ten so 0.6 prints as 0.6.
  auto tick = [&](long long k) {
    const double km = static_cast<double>(k) * m;
    return e >= 0 ? km * std::pow(10.0, e) : km / std::pow(10.0, -e);
  };
  const double step = m * std::pow(10.0, e);
  std::vector<double> t;
  for (long long k = static_cast<long long>(std::ceil(lo / step - 1e-9));
       tick(k) <= hi + step * 1e-9; ++k)
    t.push_back(tick(k));
  return t;
}

std::string line_chart(const Chart& c, const std::vector<Series>& series, bool standalone) {
  // With the legend below, lay its entries out in rows first: that sets the bottom margin.
  const double left = 74, right = c.legend_below ? 22 : 190, top = 40;
  std::vector<std::pair<double, int>> slots;  // x offset and row of each legend entry
  int legend_rows = 0;
  if (c.legend_below) {
    double x = 0.0;
    const double room = c.width - right - left;
    for (const auto& s : series) {
      const double w = 40.0 + 7.0 * static_cast<double>(s.name.size()) + 18.0;
      if (x > 0.0 && x + w > room) x = 0.0, ++legend_rows;
      slots.emplace_back(x, legend_rows);
      x += w;
    }
    if (!series.empty()) ++legend_rows;
  }
  const double bottom = legend_rows > 0 ? 62 + 22.0 * legend_rows : 56;
  double xlo, xhi, ylo, yhi;
  range_of(series, true, c.log_x, xlo, xhi);
  range_of(series, false, c.log_y, ylo, yhi);
  if (c.has_reference && usable(c.reference, c.log_y))
    ylo = std::min(ylo, c.reference), yhi = std::max(yhi, c.reference);
  if (usable(c.x_min, c.log_x)) xlo = c.x_min;
  if (usable(c.x_max, c.log_x)) xhi = c.x_max;
  const bool y_fixed = usable(c.y_min, c.log_y) && usable(c.y_max, c.log_y) && c.y_max > c.y_min;
  if (y_fixed) ylo = c.y_min, yhi = c.y_max;
  std::vector<double> yt;
  if (y_fixed) {
    yt = c.log_y ? log_ticks(ylo, yhi) : nice_ticks(ylo, yhi);
  } else if (c.log_y) {
    ylo = std::pow(10.0, std::floor(std::log10(ylo)));
    yhi = std::pow(10.0, std::ceil(std::log10(yhi)));
    yt = log_ticks(ylo, yhi);
  } else {
    yt = nice_ticks(ylo, yhi);
    const double step = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
    ylo = std::min(ylo, yt.front());
    yhi = std::max(yhi, yt.back());
    if (yt.front() > ylo) yt.insert(yt.begin(), yt.front() - step), ylo = yt.front();
  }
  const std::vector<double> xt = c.log_x ? log_ticks(xlo, xhi) : nice_ticks(xlo, xhi);
  const Scale sx{xlo, xhi, left, c.width - right, c.log_x};
  const Scale sy{ylo, yhi, c.height - bottom, top, c.log_y};

  std::string o;
  if (standalone)
    o += fmt::format(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" "
        "viewBox=\"0 0 {} {}\" font-family=\"sans-serif\" font-size=\"12\">\n",
        c.width, c.height, c.width, c.height);
  else
    o += fmt::format(
        "<svg width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" "
        "font-family=\"sans-serif\" font-size=\"12\">\n",
        c.width, c.height, c.width, c.height);
  o += fmt::format("<rect width=\"{}\" height=\"{}\" fill=\"white\"/>\n", c.width, c.height);
  o += fmt::format("<text x=\"{}\" y=\"22\" font-size=\"15\" font-weight=\"bold\">{}</text>\n",
                   left, escape(c.title));
  if (!c.note.empty())
    o += fmt::format(
        "<text x=\"{}\" y=\"{}\" font-size=\"11\" fill=\"#666\" text-anchor=\"end\">{}</text>\n",
        c.width - right, top - 6, escape(c.note));
  // Grid and ticks.
  for (double v : yt) {
    if (v < ylo || v > yhi) continue;
    const double y = sy(v);
    o += fmt::format(
        "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" "
        "stroke=\"#e5e5e5\"/>\n",
        left, y, c.width - right, y);
    o += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\">{}</text>\n", left - 6,
                     y + 4, tick_label(v));
  }
  for (double v : xt) {
    if (v < xlo || v > xhi) continue;
    const double x = sx(v);
    o += fmt::format(
        "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" "
        "stroke=\"#e5e5e5\"/>\n",
        x, top, x, c.height - bottom);
    o += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{}</text>\n", x,
                     c.height - bottom + 18, tick_label(v));
  }
  o += fmt::format(
      "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" "
      "stroke=\"#444\"/>\n",
      left, top, c.width - right - left, c.height - bottom - top);
  o += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n",
                   (left + c.width - right) / 2, c.height - bottom + 40, escape(c.x_label));
  o += fmt::format(
      "<text transform=\"translate(18 {:.1f}) rotate(-90)\" "
      "text-anchor=\"middle\">{}</text>\n",
      (top + c.height - bottom) / 2, escape(c.y_label));

  if (c.has_reference && usable(c.reference, c.log_y)) {
    const double y = sy(c.reference);
    o += fmt::format(
        "<line x1=\"{}\" y1=\"{:.1f}\" x2=\"{}\" y2=\"{:.1f}\" stroke=\"#333\" "
        "stroke-dasharray=\"6 4\"/>\n",
        left, y, c.width - right, y);
    if (c.legend_below)
      o += fmt::format("<text x=\"{}\" y=\"{:.1f}\" fill=\"#333\" text-anchor=\"end\">{}</text>\n",
                       c.width - right - 6, y - 5, escape(c.reference_label));
    else
      o += fmt::format("<text x=\"{}\" y=\"{:.1f}\" fill=\"#333\">{}</text>\n", c.width - right + 6,
                       y + 4, escape(c.reference_label));
  }

  // Lines and bands inside a nested viewport, which clips them to the plot without an id
  // (ids would clash between charts inlined in one page).
  const double pw = c.width - right - left, ph = c.height - bottom - top;
  o += fmt::format(
      "<svg x=\"{0}\" y=\"{1}\" width=\"{2}\" height=\"{3}\" viewBox=\"{0} {1} {2} {3}\" "
      "overflow=\"hidden\">\n",
      left, top, pw, ph);
  std::string legend;
  for (std::size_t i = 0; i < series.size(); ++i) {
    const Series& s = series[i];
    const char* colour = kPalette[i % std::size(kPalette)];
    if (!s.lo.empty() && s.lo.size() == s.y.size() && s.hi.size() == s.y.size()) {
      std::string upper, lower;
      for (std::size_t k = 0; k < s.x.size(); ++k) {
        if (!usable(s.x[k], c.log_x) || !usable(s.lo[k], c.log_y) || !usable(s.hi[k], c.log_y))
          continue;
        upper += fmt::format("{:.1f},{:.1f} ", sx(s.x[k]), sy(std::min(s.hi[k], yhi)));
        lower = fmt::format("{:.1f},{:.1f} ", sx(s.x[k]), sy(std::max(s.lo[k], ylo))) + lower;
      }
      if (!upper.empty())
        o += fmt::format(
            "<polygon points=\"{}{}\" fill=\"{}\" fill-opacity=\"0.18\" "
            "stroke=\"none\"/>\n",
            upper, lower, colour);
    }
    std::string pts;
    for (std::size_t k = 0; k < s.x.size() && k < s.y.size(); ++k)
      if (usable(s.x[k], c.log_x) && usable(s.y[k], c.log_y))
        pts += fmt::format("{:.1f},{:.1f} ", sx(s.x[k]), sy(s.y[k]));
    o += fmt::format("<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\"/>\n",
                     pts, colour);
    const double lx = c.legend_below ? left + slots[i].first : c.width - right + 10;
    const double ly = c.legend_below ? c.height - bottom + 58 + 22.0 * slots[i].second
                                     : top + 14 + 20.0 * static_cast<double>(i);
    legend += fmt::format(
        "<line x1=\"{}\" y1=\"{:.1f}\" x2=\"{}\" y2=\"{:.1f}\" stroke=\"{}\" "
        "stroke-width=\"3\"/>\n",
        lx, ly, lx + 24, ly, colour);
    legend +=
        fmt::format("<text x=\"{}\" y=\"{:.1f}\">{}</text>\n", lx + 30, ly + 4, escape(s.name));
  }
  o += "</svg>\n" + legend;
  o += "</svg>\n";
  return o;
}

const char* series_colour(std::size_t i) {
  return kPalette[i % std::size(kPalette)];
}

std::string heat_colour(double t) {
  // Five stops of matplotlib's viridis: perceptually uniform and readable in grey.
  static constexpr double ramp[5][3] = {
      {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  t = std::isfinite(t) ? std::clamp(t, 0.0, 1.0) * 4.0 : 0.0;
  const int i = std::min(3, static_cast<int>(t));
  const double f = t - i;
  int c[3];
  for (int k = 0; k < 3; ++k)
    c[k] = static_cast<int>(std::lround(ramp[i][k] + f * (ramp[i + 1][k] - ramp[i][k])));
  return fmt::format("rgb({},{},{})", c[0], c[1], c[2]);
}

std::string heat_map(const HeatMap& m, bool standalone) {
  const int pad = 10, title_h = m.title.empty() ? 0 : 28, legend_h = m.legend ? 40 : 0;
  const int w = std::max(m.cols * m.cell + 2 * pad, m.legend ? 220 : 0);
  const int h = m.rows * m.cell + 2 * pad + title_h + legend_h;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < m.values.size(); ++i)
    if (std::isfinite(m.values[i]) && (i >= m.kinds.size() || m.kinds[i] != '#'))
      lo = std::min(lo, m.values[i]), hi = std::max(hi, m.values[i]);
  if (!std::isfinite(lo)) lo = 0.0, hi = 1.0;
  const double span = hi > lo ? hi - lo : 1.0;
  std::string o;
  o += fmt::format(
      "<svg {}width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" "
      "font-family=\"sans-serif\" font-size=\"11\">\n",
      standalone ? "xmlns=\"http://www.w3.org/2000/svg\" " : "", w, h, w, h);
  if (!m.title.empty())
    o += fmt::format("<text x=\"{}\" y=\"19\" font-size=\"14\" font-weight=\"bold\">{}</text>\n",
                     pad, escape(m.title));
  std::string marks;  // arrows and labels go above every cell's outline
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * m.cols + c;
      const double v = i < m.values.size() ? m.values[i] : std::nan("");
      const char kind = i < m.kinds.size() ? m.kinds[i] : '.';
      const int x = pad + c * m.cell, y = title_h + pad + r * m.cell;
      const bool has_value = std::isfinite(v) && kind != '#';
      const double t = has_value ? (v - lo) / span : 0.0;
      const std::string fill = has_value ? heat_colour(t) : "#555";
      const char* stroke = kind == 'G'                  ? "#1a9850"
                           : kind == 'C' || kind == 'H' ? "#d73027"
                           : kind == 'S'                ? "#2166ac"
                                                        : "#ffffff";
      const bool special = kind == 'G' || kind == 'C' || kind == 'H' || kind == 'S';
      o += fmt::format(
          "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\" "
          "stroke=\"{}\" stroke-width=\"{}\"/>\n",
          x, y, m.cell, m.cell, fill, stroke, special ? 3 : 1);
      // Light text on the dark (low) half of the ramp, dark text on the light half.
      const bool dark = has_value && t < 0.55;
      const char* ink = dark ? "white" : "#1b1b1b";
      const bool has_arrows = i < m.arrows.size() && !m.arrows[i].empty();
      if (i < m.labels.size() && !m.labels[i].empty())
        marks +=
            fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" fill=\"{}\"{}>{}</text>\n",
                        x + m.cell / 2, has_arrows ? y + 13 : y + m.cell / 2 + 4, ink,
                        has_arrows ? " font-size=\"10\"" : "", escape(m.labels[i]));
      if (!has_arrows) continue;
      const bool wrong = i < m.wrong.size() && m.wrong[i];
      const char* colour = wrong ? "#ff1f4b" : ink;
      const double cx = x + m.cell / 2.0, cy = y + m.cell * 0.6, len = m.cell * 0.3;
      for (const auto& [dr, dc] : m.arrows[i]) {
        if (dr == 0 && dc == 0) {
          marks += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3\" fill=\"{}\"/>\n", cx,
                               cy, colour);
          continue;
        }
        const double n = std::hypot(static_cast<double>(dr), static_cast<double>(dc));
        const double ux = dc / n, uy = dr / n;  // rows grow downwards, as in SVG
        const double tx = cx + ux * len, ty = cy + uy * len;
        const double head = 5.0, half = 3.5;
        marks += fmt::format(
            "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" "
            "stroke-width=\"{}\" stroke-linecap=\"round\"/>\n",
            cx, cy, tx - ux * head * 0.8, ty - uy * head * 0.8, colour, wrong ? 2.4 : 1.8);
        marks += fmt::format(
            "<polygon points=\"{:.1f},{:.1f} {:.1f},{:.1f} {:.1f},{:.1f}\" fill=\"{}\"/>\n", tx, ty,
            tx - ux * head - uy * half, ty - uy * head + ux * half, tx - ux * head + uy * half,
            ty - uy * head - ux * half, colour);
      }
    }
  o += marks;
  if (m.legend) {
    // A colour bar of 24 steps with the two ends labelled.
    const int bx = pad, by = title_h + pad + m.rows * m.cell + 12, bw = 200, bh = 10, steps = 24;
    for (int k = 0; k < steps; ++k)
      o += fmt::format("<rect x=\"{:.2f}\" y=\"{}\" width=\"{:.2f}\" height=\"{}\" fill=\"{}\"/>\n",
                       bx + k * bw / static_cast<double>(steps), by,
                       bw / static_cast<double>(steps) + 0.3, bh, heat_colour((k + 0.5) / steps));
    const std::string low = m.legend_low.empty() ? fmt::format("{:.3g}", lo) : m.legend_low;
    const std::string high = m.legend_high.empty() ? fmt::format("{:.3g}", hi) : m.legend_high;
    o += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"10\">{}</text>\n", bx, by + bh + 12,
                     escape(low));
    o += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"10\" text-anchor=\"end\">{}</text>\n",
                     bx + bw, by + bh + 12, escape(high));
  }
  o += "</svg>\n";
  return o;
}

}  // namespace mdp::lab::plot
