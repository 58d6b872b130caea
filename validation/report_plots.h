// The report's plots, defined once: the page shows them, and WriteResultsFolder writes each as
// plots/STEM_1col.{svg,pdf}, plots/STEM_2col.{svg,pdf} and plots/STEM.csv (render/plot.h) for
// papers. Adding a plot is one entry here.
#pragma once

#include <string>
#include <vector>

#include "render/plot.h"
#include "validation/results.h"
#include "validation/statistics.h"

namespace graspcheck {

// The results folder's plot folder, relative to the folder.
constexpr const char* kPlotFolder = "plots";

struct ReportPlot {
  std::string stem;     // file stem in plots/ and the figure's anchor on the page
  std::string caption;  // what the figure shows, for the page
  std::string section;  // the report section it belongs to ("metrics", "reliability")
  Plot plot;
};

// Every plot of a run, in page order:
//   roc                   ROC curve of each metric, with its bootstrap 95 % band
//   roc_force_closure     the same, on the trials predicted force closure only (when both
//                         classes occur among them)
//   epsilon_scatter       analytic epsilon against empirical epsilon (when the wrench ran)
//   reliability_METRIC    success rate per equal-count bin of each metric, with 95 % bars
std::vector<ReportPlot> ReportPlots(const RunResults& results, const AgreementReport& agreement);

// "plots/STEM_2col.svg": the image the page shows; "plots/STEM_1col.pdf" etc. for papers.
std::string ReportPlotPath(const std::string& stem, const char* size_suffix, const char* extension);

// Writes every plot of ReportPlots into DIR/plots/. Returns the files written, relative to DIR.
Expected<std::vector<std::string>> WriteReportPlots(const std::vector<ReportPlot>& plots, const std::string& dir);

}  // namespace graspcheck
