// trials.csv, the tidy table of a run (docs/trials.md, "trials.csv"): one row per trial per
// protocol, one column per variable, one value per cell, an empty cell where a value is missing
// (never -1). Its columns are listed once, in TrialsCsvColumns(); the writer, the docs check and
// every reader's test iterate over them. Lists (contact counts, wrench directions, presets) stay
// in trials.jsonl.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "sim/trial.h"

namespace graspcheck {

// One row: a trial and one of its protocols (nullptr: the trial ran none; its one row).
struct TrialsCsvRow {
  const TrialRecord& trial;
  const ProtocolResult* protocol;
};

struct TrialsCsvColumn {
  std::string name;  // the header: lower_snake, the frame or unit in the name where it has one
  std::string unit;  // SI unit, "" when dimensionless, "0/1" for flags, "text" for names
  std::string doc;   // one line, as docs/trials.md gives it
  std::function<std::string(const TrialsCsvRow&)> cell;  // the cell's text, "" when missing
};

// The columns, in order, with one column per name in `metric_names` (MetricNames of the trials)
// after the pose columns. "<metric>" stands for them in the documentation.
std::vector<TrialsCsvColumn> TrialsCsvColumns(const std::vector<std::string>& metric_names);

// The CSV, one row per trial per protocol (a trial that could not run gets one row with an empty
// protocol). No wall times, so two runs of the same suite give the same bytes.
std::string TrialsCsv(const std::vector<TrialRecord>& trials, const std::vector<std::string>& metric_names);

// gravity6's column for one of its directions (sim/sim_params.h kGravity6Directions): "+x" ->
// "gravity6_plus_x".
std::string Gravity6Column(const std::string& direction);

}  // namespace graspcheck
