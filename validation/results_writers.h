// The outputs a finished run writes from its results: junit.xml, summary.json, trials.csv
// (validation/trials_csv.h) and report.html (validation/report_html.h), and the folder's final write
// of all of them.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "planner/error.h"
#include "validation/results.h"
#include "validation/statistics.h"

namespace graspcheck {

// JUnit XML: one test case per object x gripper x protocol; a failed unit is an <error>, an
// unstable or crashed trial a <failure>.
std::string JunitXml(const RunResults& results);

// summary.json: verdict (agreement), per-unit results, suite, inputs, versions, seeds and a
// separate "timing" block (the only part that differs between identical runs).
nlohmann::json SummaryJson(const RunResults& results, const AgreementReport& agreement);

// Writes trials.jsonl (in canonical order), trials.csv, junit.xml, plots/, report.html and, last,
// summary.json, each atomically. summary.json marks a finished run, so it is written only
// when everything else is on disk.
Status WriteResultsFolder(const RunResults& results, const std::string& dir);
Status WriteResultsFolder(const RunResults& results, const AgreementReport& agreement, const std::string& dir);

// The files WriteResultsFolder writes, relative to the folder, in the order it writes them.
const std::vector<std::string>& ResultsFolderOutputs();
// The folders it writes whole (plots/: every plot as SVG, PDF and CSV; validation/report_plots.h).
const std::vector<std::string>& ResultsFolderOutputFolders();

}  // namespace graspcheck
