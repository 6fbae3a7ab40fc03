#pragma once
/// @file
/// What a classic experiment returns: its settings, the published numbers beside the measured
/// ones with a verdict per row, tables and curves — data only; `mdplab experiment` prints it.
///
/// **Verdicts.** A check compares a measured number with a published one:
/// - *exact*: the book prints the number, or it follows in closed form from the book's setting
///   (computed by the solver suite); the tolerance is the printed precision or the certified
///   numerical bound;
/// - *statistical*: a mean over runs against a number read off a figure that was itself a mean
///   over the book's runs. The tolerance is z·s·√(1/n + 1/n_book) + the reading precision, with
///   s the spread of the measured per-run values: the standard error of the difference of the
///   two means, z = 3 (a 0.3% false-alarm rate when both sides are right), plus what reading the
///   figure cannot resolve;
/// - *claim*: a statement of the book's text ("TD was consistently better"), tested on the
///   measured numbers, with its margin in standard errors where it is statistical;
/// - *info*: context with no verdict (e.g. an asymptote the curve is still approaching).

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mdp/experiment/metrics.hpp"
#include "mdp/experiment/run.hpp"
#include "mdp/lab/svg_plot.hpp"

namespace mdp::classic {

/// How a check is judged (see the file notes).
enum class CheckKind { exact, statistical, claim, info };

/// The name of a kind: "exact", "statistical", "claim", "info".
std::string to_string(CheckKind kind);

/// One published-versus-measured row.
struct Check {
  std::string id;                    ///< stable key for scripts and tests ("td-0.1-episode-100")
  std::string quantity;              ///< what is compared, for people
  CheckKind kind = CheckKind::info;  ///< how it is judged
  std::string published;  ///< the published value as shown ("0.4", "about 25", "−25 ± 5")
  std::string measured;   ///< the measured value as shown
  /// The numbers behind `published`/`measured`/the tolerance, when the row is numeric.
  double published_value = std::numeric_limits<double>::quiet_NaN();
  double measured_value = std::numeric_limits<double>::quiet_NaN();  ///< see above
  double tolerance = std::numeric_limits<double>::quiet_NaN();       ///< see above
  std::string source;        ///< where the published value comes from, with its precision
  std::string basis;         ///< how the verdict was reached (tolerance, standard errors)
  std::optional<bool> pass;  ///< the verdict (none for info rows and inconclusive claims)
  /// A statistical claim the runs could not decide either way (|z| < 3): neither a pass nor a
  /// failure; more runs would decide it.
  bool inconclusive = false;
};

/// The mean and spread of `trials` 0/1 values of which `successes` are 1.
Summary proportion_estimate(std::int64_t successes, std::int64_t trials);

/// An exact check: passes when |measured − published| ≤ tolerance.
Check exact_check(std::string id, std::string quantity, double published, double measured,
                  double tolerance, std::string source, int digits = 4);

/// A statistical check of a mean over runs against a reading of a figure made from
/// `book_runs` runs: tolerance z·s·√(1/n + 1/book_runs) + `reading` (see the file notes).
/// `book_runs` = 0 marks an exact published value (no sampling noise on the book's side).
Check statistical_check(std::string id, std::string quantity, double published, double reading,
                        std::string source, const Summary& measured, int book_runs, int digits = 3,
                        double z = 3.0);

/// A claim of the book's text, judged by `holds`; `basis` says how.
Check claim_check(std::string id, std::string quantity, std::string published, std::string measured,
                  bool holds, std::string source, std::string basis);

/// A claim judged by a significance margin `z` (in standard errors) in the claimed direction:
/// it holds when z ≥ 3 (and `also` is true), fails when z ≤ −3 (or `also` is false), and is
/// inconclusive in between. `basis` is prefixed to the margin in the explanation.
Check significance_claim(std::string id, std::string quantity, std::string published,
                         std::string measured, double z, std::string source, std::string basis,
                         bool also = true);

/// A row of context without a verdict.
Check info_row(std::string id, std::string quantity, std::string reference, std::string measured,
               std::string source, std::string basis = "");

/// A named setting of the experiment ("α", "0.5").
struct Setting {
  std::string name;   ///< the parameter
  std::string value;  ///< its value, as text
};

/// A table cell: the text shown, and its number when it has one (for JSON and CSV).
struct Cell {
  std::string text;                                         ///< as displayed
  double value = std::numeric_limits<double>::quiet_NaN();  ///< NaN when not numeric
};

/// A number cell shown with `digits` significant digits (or `fixed` decimals when ≥ 0).
Cell number_cell(double x, int digits = 4, int fixed = -1);
/// A text cell.
Cell text_cell(std::string text);

/// A table of data (values after k sweeps, learned policies, per-configuration summaries).
struct Table {
  std::string id;                       ///< stable key
  std::string title;                    ///< a caption
  std::vector<std::string> columns;     ///< the header
  std::vector<std::vector<Cell>> rows;  ///< the cells, row by row
};

/// One curve of a graph, with its optional band: the plot model of the SVG charts.
using Curve = lab::plot::Series;

/// The data of one of the book's graphs.
struct Plot {
  std::string id;                   ///< stable key
  std::string title;                ///< the figure it reproduces
  std::string x_label;              ///< abscissa
  std::string y_label;              ///< ordinate
  bool log_x = false;               ///< logarithmic abscissa
  bool log_y = false;               ///< logarithmic ordinate
  std::vector<Curve> curves;        ///< the lines
  std::optional<double> reference;  ///< a dashed horizontal line (an optimum)
  std::string reference_label;      ///< its legend
  /// The bottom of the book's vertical range, when it clips the curves (−100 for the cliff).
  std::optional<double> y_min;
  /// The top of the book's vertical range, when it clips the curves.
  std::optional<double> y_max;
};

/// Everything an experiment produced.
struct Result {
  std::string name;                ///< the experiment's name (`td-vs-mc`)
  std::string title;               ///< a human title
  std::string source;              ///< the book's example and figure
  std::vector<Setting> settings;   ///< the settings used
  std::vector<Check> checks;       ///< published versus measured
  std::vector<Table> tables;       ///< data tables
  std::vector<Plot> plots;         ///< curves
  std::vector<std::string> notes;  ///< remarks (deviations from the book, definitions)
  int runs = 0;                    ///< independent runs per configuration (0: none)
  std::uint64_t seed = 0;          ///< the seed
  int threads = 1;                 ///< worker threads used
  double seconds = 0.0;            ///< wall time
  bool partial = false;            ///< stopped early: only completed parts are reported

  /// Number of checks with a verdict that passed.
  int passed() const;
  /// Number of checks with a verdict that failed.
  int failed() const;
  /// Number of claims the runs could not decide.
  int inconclusive() const;
  /// The check with id `id`, or null.
  const Check* find_check(std::string_view id) const;
  /// The table with id `id`, or null.
  const Table* find_table(std::string_view id) const;
  /// The plot with id `id`, or null.
  const Plot* find_plot(std::string_view id) const;
};

/// How to run an experiment. An absent optional means "the experiment's default".
struct RunOptions {
  /// Independent runs per configuration (at least 1); absent: the experiment's default (the
  /// book's count). Exact dynamic-programming experiments have no runs and refuse it.
  std::optional<int> runs;
  /// The experiment's seed: run i of every configuration draws from `Rng(seed, i)` (common
  /// random numbers across configurations, as the book's Dyna experiment holds its seed).
  std::uint64_t seed = 0;
  /// Worker threads (0: one per core); results never depend on it.
  int threads = 0;
  /// Called about ten times a second with the fraction done; returning false stops the
  /// experiment, whose result is then marked partial.
  std::function<bool(double fraction)> on_progress;
};

/// Splits an experiment's progress over sequential stages of given weights, and remembers a
/// stop request. `callback(i)` is the `ExperimentOptions::on_progress` of stage i.
class StageProgress {
 public:
  /// Stages with relative weights `weights` (e.g. the steps each will take).
  StageProgress(const RunOptions& options, std::vector<double> weights);
  /// The progress callback of stage `i` (run_experiment calls it only while a run lasts more
  /// than a tenth of a second, so stages also report their start with `begin`).
  std::function<bool(std::int64_t done, std::int64_t total)> callback(std::size_t i);
  /// Reports the start of stage `i`; false when the experiment must stop (before the stage).
  bool begin(std::size_t i);
  /// Whether a stop was requested.
  bool stopped() const noexcept { return stopped_; }
  /// Runs stage `i`: `run_experiment(env, config, o)` reporting through this stage's callback.
  /// Returns nothing and marks `res` partial when the experiment was stopped before or during
  /// the stage; otherwise records the threads used in `res`.
  std::optional<ExperimentResult> run(std::size_t i, const Environment& env,
                                      const LearnerConfig& config, ExperimentOptions o,
                                      Result& res);

 private:
  const RunOptions* options_;
  std::vector<double> start_;  // cumulative weight before each stage, normalised
  std::vector<double> weight_;
  bool stopped_ = false;
};

/// `x` with `digits` significant digits ("0.2357", "−14", "1.2e-05").
std::string format_number(double x, int digits = 4);

/// `x` with `decimals` digits after the point ("−1.7").
std::string format_fixed(double x, int decimals);

}  // namespace mdp::classic
