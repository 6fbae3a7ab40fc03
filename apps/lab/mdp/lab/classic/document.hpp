#pragma once
/// @file
/// A classic experiment as documents: its result as JSON, text, CSV and one SVG of its
/// curves, and the catalogue and published numbers as JSON, text and CSV — what
/// `mdplab experiment` prints and writes.

#include <nlohmann/json.hpp>
#include <string>

#include "mdp/lab/classic/registry.hpp"
#include "mdp/lab/classic/report.hpp"

namespace mdp::classic {

/// An experiment's catalogue entry with its published numbers.
nlohmann::json info_json(const ExperimentInfo& e);
/// A result as JSON (docs/experiments.md lists the fields).
nlohmann::json result_json(const Result& r);
/// A result's checks as CSV, one line per check.
std::string result_csv(const Result& r);
/// A result as text: settings, published against measured with verdicts, how each row was
/// judged, the tables and the notes.
std::string result_text(const Result& r);
/// Every plot of a result stacked in one SVG document, curves clipped to the book's axes.
/// Throws `InvalidArgument` when the experiment has no curves.
std::string result_svg(const Result& r);
/// The catalogue as JSON, CSV and an aligned table.
nlohmann::json experiment_list_json();
/// See `experiment_list_json`.
std::string experiment_list_csv();
/// See `experiment_list_json`.
std::string experiment_list_text();
/// The published numbers an experiment is judged against, as CSV and as text.
std::string published_csv(const ExperimentInfo& e);
/// See `published_csv`.
std::string published_text(const ExperimentInfo& e);

}  // namespace mdp::classic
