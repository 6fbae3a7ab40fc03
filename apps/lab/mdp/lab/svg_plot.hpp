#pragma once
// Self-contained SVG charts for reports: line charts with confidence bands and optional log
// axes, and heat maps of grid values with policy arrows. No external resources, so the SVG can
// be written to a file or inlined in an HTML page.

#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace mdp::lab::plot {

/// One line of a chart, with an optional band (lo, hi) drawn behind it (e.g. a 95% CI).
struct Series {
  std::string name;        ///< legend text
  std::vector<double> x;   ///< abscissae (increasing)
  std::vector<double> y;   ///< ordinates (NaN points are skipped)
  std::vector<double> lo;  ///< lower edge of the band: empty or the same size as y
  std::vector<double> hi;  ///< upper edge of the band: empty or the same size as y
};

/// Axis and chart settings.
struct Chart {
  std::string title;    ///< drawn above the plot
  std::string x_label;  ///< under the abscissa
  std::string y_label;  ///< beside the ordinate
  bool log_x = false;   ///< logarithmic abscissa (non-positive x are skipped)
  bool log_y = false;   ///< logarithmic ordinate (non-positive y are skipped)
  int width = 760;      ///< in pixels
  int height = 440;     ///< in pixels
  /// Optional horizontal reference line (e.g. the exact optimum), drawn dashed.
  bool has_reference = false;
  double reference = 0.0;       ///< its ordinate
  std::string reference_label;  ///< its legend text
  /// Put the legend in rows under the plot instead of in a column on its right (for narrow
  /// charts); the reference label then goes inside the plot.
  bool legend_below = false;
  /// Explicit axis ranges (NaN: from the data). Lines and bands are clipped to the plot.
  double x_min = std::numeric_limits<double>::quiet_NaN();
  double x_max = std::numeric_limits<double>::quiet_NaN();  ///< see `x_min`
  double y_min = std::numeric_limits<double>::quiet_NaN();  ///< see `x_min`
  double y_max = std::numeric_limits<double>::quiet_NaN();  ///< see `x_min`
  /// A short remark drawn small at the top right (e.g. "early points off the scale").
  std::string note;
};

/// An SVG document (or fragment, with `standalone` false) with one line per series.
std::string line_chart(const Chart& chart, const std::vector<Series>& series,
                       bool standalone = true);

/// A heat map of a grid: `values` row-major (NaN: a cell with no value, drawn as a wall),
/// each cell labelled with `labels` (e.g. the value and policy arrows; may be empty).
struct HeatMap {
  std::string title;                ///< drawn above the map
  int rows = 0;                     ///< grid height
  int cols = 0;                     ///< grid width
  std::vector<double> values;       ///< rows × cols, row-major
  std::vector<std::string> labels;  ///< rows × cols texts, or empty
  /// One character per cell for special cells ('#' wall, 'G' goal, 'C' cliff, 'H' hole, 'S'
  /// start), drawn as an outline colour; may be empty.
  std::vector<char> kinds;
  int cell = 48;  ///< cell size in pixels
  /// Per cell, the moves (drow, dcol) to draw as arrows from its centre — a policy's actions;
  /// (0, 0) draws a dot. May be empty; with arrows, the label moves to the top of the cell.
  std::vector<std::vector<std::pair<int, int>>> arrows;
  /// Per cell, non-zero to draw its arrows as wrong (red), e.g. a greedy action that is not
  /// optimal. May be empty.
  std::vector<char> wrong;
  /// Draw a colour bar under the map, labelled with the lowest and highest value.
  bool legend = false;
  /// The texts of the colour bar's ends (default: the values with 3 significant digits).
  std::string legend_low;   ///< left end of the colour bar
  std::string legend_high;  ///< right end of the colour bar
};

/// An SVG heat map (viridis: dark purple low, yellow high).
std::string heat_map(const HeatMap& map, bool standalone = true);

/// The colour of series `i` of a line chart (Tableau 10), so that tables can match the lines.
const char* series_colour(std::size_t i);

/// The heat-map colour (viridis) at t ∈ [0, 1], as `rgb(r,g,b)`.
std::string heat_colour(double t);

/// Escapes text for XML/HTML.
std::string escape(const std::string& text);

/// "Nice" tick positions covering [lo, hi] (about `target` of them): 1, 2, 5 × 10^k steps.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

}  // namespace mdp::lab::plot
