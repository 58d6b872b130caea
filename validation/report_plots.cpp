#include "validation/report_plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "planner/file_io.h"
#include "validation/trial_verdict.h"

namespace graspcheck {
namespace {
namespace fs = std::filesystem;

std::string Short(double v) {
  if (!std::isfinite(v)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string Fixed3(double v) {
  if (!std::isfinite(v)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

// ROC curves of every metric of a group, each with its band under it.
Plot RocPlot(const AgreementGroup& g) {
  Plot p;
  p.title = "ROC curves";
  p.x_label = "false positive rate";
  p.y_label = "true positive rate (held)";
  p.diagonal = true;
  p.legend = Plot::Legend::kLowerRight;
  int k = 0;
  for (const auto& m : g.metrics) {
    if (m.roc.size() >= 2) {
      if (!m.roc_band.empty()) {
        PlotSeries band;
        band.kind = PlotSeries::Kind::kBand;
        band.color = k;
        for (const auto& b : m.roc_band) {
          band.x.push_back(b.fpr);
          band.lo.push_back(b.tpr_lo);
          band.hi.push_back(b.tpr_hi);
        }
        p.series.push_back(band);
      }
      PlotSeries line;
      line.kind = PlotSeries::Kind::kStep;
      line.color = k;
      line.label = m.metric + " (AUC " + Fixed3(m.roc_auc.value) + ")";
      for (const auto& pt : m.roc) {
        line.x.push_back(pt.fpr);
        line.y.push_back(pt.tpr);
      }
      p.series.push_back(line);
    }
    ++k;
  }
  return p;
}

Plot ReliabilityPlot(const MetricAgreement& m) {
  Plot p;
  p.title = "success rate by " + m.metric + " bin";
  p.x_label = m.metric + " bin (equal counts; range of each bin)";
  p.y_label = "share held";
  p.legend = Plot::Legend::kNone;
  PlotSeries bars;
  bars.kind = PlotSeries::Kind::kBars;
  bars.label = "held";
  for (size_t b = 0; b < m.reliability.size(); ++b) {
    const auto& rb = m.reliability[b];
    // A closed range in words, so that neither end can read as a negative number.
    const std::string range = rb.metric_lo == rb.metric_hi ? Short(rb.metric_lo)
                                                           : Short(rb.metric_lo) + " to " + Short(rb.metric_hi);
    p.x_categories.push_back(range + " (n=" + std::to_string(rb.n) + ")");
    bars.x.push_back(static_cast<double>(b));
    bars.y.push_back(std::isfinite(rb.success_rate.value) ? rb.success_rate.value : 0);
    bars.lo.push_back(rb.success_rate.lo);
    bars.hi.push_back(rb.success_rate.hi);
  }
  p.series.push_back(bars);
  return p;
}

}  // namespace

std::vector<ReportPlot> ReportPlots(const RunResults& r, const AgreementReport& a) {
  std::vector<ReportPlot> plots;
  plots.push_back({"roc", "ROC curve of each metric against held in all protocols, with its 95% bootstrap band",
                   "metrics", RocPlot(a.overall)});
  const AgreementGroup& fc = a.force_closure_only;
  const bool fc_has_curves =
      std::any_of(fc.metrics.begin(), fc.metrics.end(), [](const MetricAgreement& m) { return m.roc.size() >= 2; });
  if (fc_has_curves) {
    ReportPlot fp{"roc_force_closure",
                  "ROC curves on the " + std::to_string(fc.n) + " trials predicted force closure only", "force-closure",
                  RocPlot(fc)};
    fp.plot.title = "ROC curves, predicted force closure only";
    plots.push_back(fp);
  }

  Plot scatter;
  scatter.title = "analytic epsilon against empirical epsilon";
  scatter.x_label = "analytic \xCE\xB5 (Ferrari-Canny L1)";
  scatter.y_label = "empirical \xCE\xB5 (wrench protocol)";
  scatter.legend = Plot::Legend::kUpperLeft;
  PlotSeries held, failed;
  held.kind = failed.kind = PlotSeries::Kind::kPoints;
  held.label = "held all";
  held.color = 2;
  failed.label = "failed";
  failed.color = 1;
  double xmax = 0, ymax = 0;
  for (const auto& t : r.trials) {
    double eps;
    if (!TrialCounts(t) || t.empirical_epsilon < 0 || !TrialMetric(t, "epsilon", &eps) || !std::isfinite(eps)) continue;
    PlotSeries& s = t.held_all ? held : failed;
    s.x.push_back(eps);
    s.y.push_back(t.empirical_epsilon);
    xmax = std::max(xmax, eps);
    ymax = std::max(ymax, t.empirical_epsilon);
  }
  if (!held.x.empty() || !failed.x.empty()) {
    scatter.x_max = xmax > 0 ? xmax * 1.05 : 1;
    scatter.y_max = ymax > 0 ? ymax * 1.05 : 1;
    scatter.series = {held, failed};
    plots.push_back({"epsilon_scatter", "analytic \xCE\xB5 against empirical \xCE\xB5 (wrench protocol)", "metrics", scatter});
  }

  for (const auto& m : a.overall.metrics)
    if (!m.reliability.empty())
      plots.push_back({"reliability_" + m.metric,
                       "share held per equal-count bin of " + m.metric + ", with 95% bootstrap bars", "reliability",
                       ReliabilityPlot(m)});
  return plots;
}

std::string ReportPlotPath(const std::string& stem, const char* size_suffix, const char* extension) {
  return std::string(kPlotFolder) + "/" + stem + "_" + size_suffix + "." + extension;
}

Expected<std::vector<std::string>> WriteReportPlots(const std::vector<ReportPlot>& plots, const std::string& dir) {
  const fs::path folder = fs::path(dir) / kPlotFolder;
  if (auto s = MakeDirectories(folder.string()); !s) return s.error();
  std::vector<std::string> written;
  for (const auto& p : plots) {
    auto files = WritePlotFiles(p.plot, folder.string(), p.stem);
    if (!files) return files.error();
    for (const auto& f : *files) written.push_back(std::string(kPlotFolder) + "/" + f);
  }
  return written;
}

}  // namespace graspcheck
