#include "validation/statistics.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <thread>

#include "planner/metrics.h"

namespace graspcheck {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Relative slack when comparing hypergeometric probabilities, so that tables exactly as
// likely as the observed one are not lost to rounding (R's fisher.test uses 1 + 1e-7).
constexpr double kFisherRelativeSlack = 1e-7;

uint64_t HashString(const std::string& s) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a offset basis
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

double Mean(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double Pearson(const std::vector<double>& x, const std::vector<double>& y) {
  const size_t n = x.size();
  if (n < 3) return kNaN;
  const double mx = Mean(x), my = Mean(y);
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t i = 0; i < n; ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (sxx <= 0 || syy <= 0) return kNaN;
  return sxy / std::sqrt(sxx * syy);
}

double LogFactorial(int n) { return std::lgamma(static_cast<double>(n) + 1.0); }

// Percentile interval from bootstrap replicates (NaNs dropped).
Interval MakeInterval(double value, std::vector<double> replicates, double confidence) {
  Interval out;
  out.value = value;
  replicates.erase(std::remove_if(replicates.begin(), replicates.end(), [](double v) { return std::isnan(v); }),
                   replicates.end());
  out.valid_resamples = static_cast<int>(replicates.size());
  // Fewer than this many defined replicates gives no meaningful 95 % tail.
  constexpr int kMinValidResamples = 20;
  if (out.valid_resamples < kMinValidResamples || std::isnan(value)) {
    out.lo = out.hi = kNaN;
    return out;
  }
  std::sort(replicates.begin(), replicates.end());
  const double alpha = 1.0 - confidence;
  out.lo = SortedQuantile(replicates, alpha / 2);
  out.hi = SortedQuantile(replicates, 1.0 - alpha / 2);
  return out;
}

struct TableCounts {
  int tp = 0, fp = 0, fn = 0, tn = 0;
  double accuracy() const { const int n = tp + fp + fn + tn; return n ? double(tp + tn) / n : kNaN; }
  double precision() const { return tp + fp ? double(tp) / (tp + fp) : kNaN; }
  double npv() const { return fn + tn ? double(tn) / (fn + tn) : kNaN; }
};

double Median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  return SortedQuantile(v, 0.5);
}

// Everything one metric needs on one (re)sample, given as indices into the group's samples.
struct MetricStats {
  double auc = kNaN, spearman = kNaN;
  TableCounts table;
  std::vector<double> bin_rates;
  std::vector<double> tpr_at_grid;  // kRocBandPoints values; empty without both classes
};

double GridFpr(int k) { return double(k) / (kRocBandPoints - 1); }

// The ROC curve's step value (the highest TPR reached at FPR <= the grid point) on the grid.
std::vector<double> TprOnGrid(const std::vector<double>& scores, const std::vector<bool>& labels) {
  const std::vector<RocPoint> curve = RocCurve(scores, labels);
  if (curve.empty()) return {};
  std::vector<double> out(kRocBandPoints, 0.0);
  size_t c = 0;
  for (int k = 0; k < kRocBandPoints; ++k) {
    while (c + 1 < curve.size() && curve[c + 1].fpr <= GridFpr(k) + 1e-12) ++c;
    out[k] = curve[c].tpr;
  }
  return out;
}

struct MetricSetup {
  std::string name;
  double threshold = 0;
  std::vector<double> bin_upper;  // upper edge of each bin but the last (value <= edge)
};

// Bin of v given the upper edges of every bin but the last (value <= edge).
int BinOf(const std::vector<double>& bin_upper, double v) {
  int b = 0;
  while (b < static_cast<int>(bin_upper.size()) && v > bin_upper[b]) ++b;
  return b;
}
int BinOf(const MetricSetup& setup, double v) { return BinOf(setup.bin_upper, v); }

// Upper edges of `bins` equal-count bins of the values (the quantiles b / bins), all but the last.
std::vector<double> EqualCountEdges(std::vector<double> values, int bins) {
  std::sort(values.begin(), values.end());
  std::vector<double> upper;
  for (int b = 1; b < bins && !values.empty(); ++b) upper.push_back(SortedQuantile(values, double(b) / bins));
  return upper;
}

// Dense per-metric columns of the samples, so resamples need no map lookups.
struct Columns {
  std::vector<std::vector<double>> values;  // [metric][sample], NaN when missing
  std::vector<char> held;                   // [sample]
  std::vector<double> empirical;            // [sample]
};

Columns MakeColumns(const std::vector<AgreementSample>& samples, const std::vector<std::string>& metric_names) {
  Columns c;
  c.values.assign(metric_names.size(), std::vector<double>(samples.size(), kNaN));
  for (size_t i = 0; i < samples.size(); ++i) {
    c.held.push_back(samples[i].held_all ? 1 : 0);
    c.empirical.push_back(samples[i].empirical_epsilon);
    for (size_t m = 0; m < metric_names.size(); ++m) {
      auto it = samples[i].metrics.find(metric_names[m]);
      if (it != samples[i].metrics.end() && std::isfinite(it->second)) c.values[m][i] = it->second;
    }
  }
  return c;
}

MetricStats Evaluate(const Columns& cols, size_t metric, const std::vector<int>& idx, const MetricSetup& setup,
                     int bins, bool want_band = false) {
  MetricStats s;
  std::vector<double> scores;
  std::vector<bool> labels;
  std::vector<double> rank_x, rank_y;
  scores.reserve(idx.size());
  labels.reserve(idx.size());
  std::vector<int> bin_n(bins, 0), bin_held(bins, 0);
  const std::vector<double>& values = cols.values[metric];
  for (int i : idx) {
    const double v = values[i];
    if (std::isnan(v)) continue;
    const bool held = cols.held[i] != 0;
    scores.push_back(v);
    labels.push_back(held);
    if (cols.empirical[i] >= 0) {
      rank_x.push_back(v);
      rank_y.push_back(cols.empirical[i]);
    }
    const bool predicted = v > setup.threshold;
    if (predicted && held) ++s.table.tp;
    if (predicted && !held) ++s.table.fp;
    if (!predicted && held) ++s.table.fn;
    if (!predicted && !held) ++s.table.tn;
    const int b = BinOf(setup, v);
    ++bin_n[b];
    if (held) ++bin_held[b];
  }
  s.auc = RocAuc(scores, labels);
  if (want_band) s.tpr_at_grid = TprOnGrid(scores, labels);
  s.spearman = SpearmanCorrelation(rank_x, rank_y);
  s.bin_rates.resize(bins);
  for (int b = 0; b < bins; ++b) s.bin_rates[b] = bin_n[b] ? double(bin_held[b]) / bin_n[b] : kNaN;
  return s;
}

TableCounts ForceClosureTable(const std::vector<AgreementSample>& samples, const std::vector<int>& idx) {
  TableCounts t;
  for (int i : idx) {
    const bool p = samples[i].predicted_force_closure, h = samples[i].held_all;
    if (p && h) ++t.tp;
    if (p && !h) ++t.fp;
    if (!p && h) ++t.fn;
    if (!p && !h) ++t.tn;
  }
  return t;
}

ConfusionTable MakeTable(double threshold, const TableCounts& point, const std::vector<TableCounts>& reps,
                         double confidence) {
  ConfusionTable t;
  t.threshold = threshold;
  t.predicted_held = point.tp;
  t.predicted_not_held = point.fp;
  t.rejected_held = point.fn;
  t.rejected_not_held = point.tn;
  std::vector<double> acc, prec, npv;
  for (const auto& r : reps) {
    acc.push_back(r.accuracy());
    prec.push_back(r.precision());
    npv.push_back(r.npv());
  }
  t.accuracy = MakeInterval(point.accuracy(), acc, confidence);
  t.precision = MakeInterval(point.precision(), prec, confidence);
  t.negative_predictive = MakeInterval(point.npv(), npv, confidence);
  return t;
}

struct GroupOutput {
  AgreementGroup group;
  std::vector<std::vector<double>> auc_replicates;  // [metric][resample], for the margin
  TableCounts fc_point;
  std::vector<TableCounts> fc_reps;
};

GroupOutput AnalyzeGroup(const std::string& name, const std::vector<AgreementSample>& samples, const Columns& cols,
                         const std::vector<int>& members, const std::vector<std::string>& metric_names,
                         const AgreementParams& params) {
  GroupOutput out;
  out.group.group = name;
  out.group.n = static_cast<int>(members.size());
  for (int i : members) out.group.held += samples[i].held_all ? 1 : 0;
  const int bins = std::max(1, params.reliability_bins);

  std::vector<MetricSetup> setups;
  for (const auto& m : metric_names) {
    MetricSetup setup;
    setup.name = m;
    std::vector<double> values;
    for (int i : members) {
      auto it = samples[i].metrics.find(m);
      if (it != samples[i].metrics.end() && std::isfinite(it->second)) values.push_back(it->second);
    }
    setup.threshold = MetricThresholdIsZero(m) ? 0.0 : Median(values);
    if (std::isnan(setup.threshold)) setup.threshold = 0;
    setup.bin_upper = EqualCountEdges(std::move(values), bins);
    setups.push_back(setup);
  }

  // Point estimates.
  std::vector<MetricStats> point;
  for (size_t m = 0; m < setups.size(); ++m) point.push_back(Evaluate(cols, m, members, setups[m], bins));
  out.fc_point = ForceClosureTable(samples, members);

  // Paired bootstrap: the same resamples serve every metric, so differences are meaningful.
  std::mt19937_64 rng(params.seed ^ HashString(name));
  const size_t n = members.size();
  std::vector<std::vector<MetricStats>> reps(setups.size());
  std::vector<int> idx(n);
  for (int r = 0; r < params.bootstrap_samples && n > 0; ++r) {
    for (size_t k = 0; k < n; ++k) idx[k] = members[UniformIndex(rng(), n)];
    for (size_t m = 0; m < setups.size(); ++m)
      reps[m].push_back(Evaluate(cols, m, idx, setups[m], bins, /*want_band=*/true));
    out.fc_reps.push_back(ForceClosureTable(samples, idx));
  }

  for (size_t m = 0; m < setups.size(); ++m) {
    MetricAgreement a;
    a.metric = setups[m].name;
    std::vector<double> scores;
    std::vector<bool> labels;
    for (int i : members) {
      auto it = samples[i].metrics.find(a.metric);
      if (it == samples[i].metrics.end() || !std::isfinite(it->second)) continue;
      scores.push_back(it->second);
      labels.push_back(samples[i].held_all);
      ++a.n;
      a.held += samples[i].held_all ? 1 : 0;
      if (samples[i].empirical_epsilon >= 0) ++a.spearman_n;
    }
    a.roc = RocCurve(scores, labels);
    std::vector<double> auc_r, sp_r;
    std::vector<TableCounts> tab_r;
    for (const auto& s : reps[m]) {
      auc_r.push_back(s.auc);
      sp_r.push_back(s.spearman);
      tab_r.push_back(s.table);
    }
    out.auc_replicates.push_back(auc_r);
    a.roc_auc = MakeInterval(point[m].auc, auc_r, params.confidence);
    a.spearman = MakeInterval(point[m].spearman, sp_r, params.confidence);
    a.table = MakeTable(setups[m].threshold, point[m].table, tab_r, params.confidence);
    const TableCounts& pt = point[m].table;
    a.degenerate = a.n > 0 && (pt.tp + pt.fp == 0 || pt.fn + pt.tn == 0);
    // The band: per grid point, the percentile interval of the resamples' TPR.
    std::vector<std::vector<double>> grid(kRocBandPoints);
    for (const auto& s : reps[m])
      for (size_t k = 0; k < s.tpr_at_grid.size(); ++k) grid[k].push_back(s.tpr_at_grid[k]);
    for (int k = 0; k < kRocBandPoints && !a.roc.empty(); ++k) {
      const Interval i = MakeInterval(0.0, grid[k], params.confidence);
      if (std::isnan(i.lo)) {
        a.roc_band.clear();
        break;
      }
      a.roc_band.push_back({GridFpr(k), i.lo, i.hi});
    }
    // Reliability bins: edges from the full sample, rates re-estimated on each resample.
    std::vector<std::vector<double>> bin_values(bins);
    for (size_t k = 0; k < scores.size(); ++k) bin_values[BinOf(setups[m], scores[k])].push_back(scores[k]);
    for (int b = 0; b < bins; ++b) {
      ReliabilityBin rb;
      rb.n = static_cast<int>(bin_values[b].size());
      if (rb.n == 0) continue;
      for (size_t k = 0; k < scores.size(); ++k)
        if (BinOf(setups[m], scores[k]) == b && labels[k]) ++rb.held;
      rb.metric_lo = *std::min_element(bin_values[b].begin(), bin_values[b].end());
      rb.metric_hi = *std::max_element(bin_values[b].begin(), bin_values[b].end());
      rb.metric_mean = Mean(bin_values[b]);
      std::vector<double> rates;
      for (const auto& s : reps[m]) rates.push_back(s.bin_rates[b]);
      rb.success_rate = MakeInterval(point[m].bin_rates[b], rates, params.confidence);
      a.reliability.push_back(rb);
    }
    out.group.metrics.push_back(a);
  }
  return out;
}

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

std::vector<double> AverageRanks(const std::vector<double>& x) {
  const size_t n = x.size();
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return x[a] < x[b]; });
  std::vector<double> ranks(n);
  size_t i = 0;
  while (i < n) {
    size_t j = i;
    while (j + 1 < n && x[order[j + 1]] == x[order[i]]) ++j;
    const double r = 0.5 * (double(i + 1) + double(j + 1));
    for (size_t k = i; k <= j; ++k) ranks[order[k]] = r;
    i = j + 1;
  }
  return ranks;
}

double RocAuc(const std::vector<double>& scores, const std::vector<bool>& labels) {
  size_t pos = 0;
  for (bool l : labels) pos += l ? 1 : 0;
  const size_t neg = labels.size() - pos;
  if (pos == 0 || neg == 0) return kNaN;
  const std::vector<double> ranks = AverageRanks(scores);
  double rank_sum = 0;
  for (size_t i = 0; i < labels.size(); ++i)
    if (labels[i]) rank_sum += ranks[i];
  const double u = rank_sum - double(pos) * double(pos + 1) / 2.0;
  return u / (double(pos) * double(neg));
}

std::vector<RocPoint> RocCurve(const std::vector<double>& scores, const std::vector<bool>& labels) {
  std::vector<RocPoint> curve;
  size_t pos = 0;
  for (bool l : labels) pos += l ? 1 : 0;
  const size_t neg = labels.size() - pos;
  if (pos == 0 || neg == 0) return curve;
  std::vector<size_t> order(scores.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return scores[a] > scores[b]; });
  curve.push_back({std::numeric_limits<double>::infinity(), 0.0, 0.0});
  size_t tp = 0, fp = 0, i = 0;
  while (i < order.size()) {
    const double t = scores[order[i]];
    while (i < order.size() && scores[order[i]] == t) {
      (labels[order[i]] ? tp : fp)++;
      ++i;
    }
    curve.push_back({t, double(fp) / neg, double(tp) / pos});
  }
  return curve;
}

double SpearmanCorrelation(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size() || x.size() < 3) return kNaN;
  return Pearson(AverageRanks(x), AverageRanks(y));
}

double FisherExactTwoSided(int a, int b, int c, int d) {
  if (a < 0 || b < 0 || c < 0 || d < 0) return kNaN;
  const int row1 = a + b, row2 = c + d, col1 = a + c, n = a + b + c + d;
  if (n == 0) return 1.0;
  auto log_p = [&](int x) {  // hypergeometric: x in the top-left cell
    return LogFactorial(row1) + LogFactorial(row2) + LogFactorial(col1) + LogFactorial(n - col1) - LogFactorial(n) -
           LogFactorial(x) - LogFactorial(row1 - x) - LogFactorial(col1 - x) - LogFactorial(row2 - col1 + x);
  };
  const double observed = log_p(a);
  const int lo = std::max(0, col1 - row2), hi = std::min(row1, col1);
  double p = 0;
  for (int x = lo; x <= hi; ++x) {
    const double lp = log_p(x);
    if (lp <= observed + std::log1p(kFisherRelativeSlack)) p += std::exp(lp);
  }
  return std::min(1.0, p);
}

Interval BootstrapInterval(double value, std::vector<double> replicates, double confidence) {
  return MakeInterval(value, std::move(replicates), confidence);
}

uint64_t UniformIndex(uint64_t raw, uint64_t n) {
  return static_cast<uint64_t>((static_cast<unsigned __int128>(raw) * n) >> 64);
}

double SortedQuantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return kNaN;
  const double h = q * double(sorted.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(h));
  if (i + 1 >= sorted.size()) return sorted.back();
  return sorted[i] + (h - double(i)) * (sorted[i + 1] - sorted[i]);
}

bool MetricThresholdIsZero(const std::string& metric) {
  const MetricInfo* m = FindMetric(metric);
  return m && m->threshold == MetricThreshold::kPositive;
}

AgreementReport ComputeAgreement(const std::vector<AgreementSample>& samples,
                                 const std::vector<std::string>& metric_names, const AgreementParams& params) {
  AgreementReport report;
  std::vector<int> all(samples.size());
  std::iota(all.begin(), all.end(), 0);
  const Columns cols = MakeColumns(samples, metric_names);
  std::map<std::string, std::vector<int>> groups, grippers;
  std::vector<int> force_closure;
  for (size_t i = 0; i < samples.size(); ++i) {
    groups[samples[i].group].push_back(static_cast<int>(i));
    if (!samples[i].gripper.empty()) grippers[samples[i].gripper].push_back(static_cast<int>(i));
    if (samples[i].predicted_force_closure) force_closure.push_back(static_cast<int>(i));
  }
  // Every group has its own generator (seeded by its name), so the work splits freely:
  // job 0 is the whole sample, then each object, then each gripper, then the force-closure
  // subset; workers take jobs in turn. Grippers and the subset seed with a prefixed name so
  // that an object and a gripper of the same name still draw different resamples.
  const std::string kGripperSeed = "gripper:", kForceClosure = "force_closure";
  std::vector<std::pair<std::string, const std::vector<int>*>> jobs = {{"", &all}};
  for (const auto& [name, members] : groups) jobs.push_back({name, &members});
  const size_t first_gripper = jobs.size();
  for (const auto& [name, members] : grippers) jobs.push_back({kGripperSeed + name, &members});
  jobs.push_back({kForceClosure, &force_closure});
  std::vector<GroupOutput> outputs(jobs.size());
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t j = next++; j < jobs.size(); j = next++)
      outputs[j] = AnalyzeGroup(jobs[j].first, samples, cols, *jobs[j].second, metric_names, params);
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < std::min<int>(params.threads, static_cast<int>(jobs.size())); ++t) threads.emplace_back(work);
  work();
  for (auto& t : threads) t.join();
  GroupOutput& overall = outputs[0];
  report.overall = overall.group;
  report.force_closure = MakeTable(0.0, overall.fc_point, overall.fc_reps, params.confidence);
  for (size_t j = 1; j < first_gripper; ++j) report.per_object.push_back(std::move(outputs[j].group));
  for (size_t j = first_gripper; j + 1 < outputs.size(); ++j) {
    outputs[j].group.group = outputs[j].group.group.substr(kGripperSeed.size());
    report.per_gripper.push_back(std::move(outputs[j].group));
  }
  report.force_closure_only = std::move(outputs.back().group);

  // Winner: highest defined AUC; ties broken by the order of metric_names.
  int best = -1, second = -1;
  for (size_t m = 0; m < report.overall.metrics.size(); ++m) {
    const double auc = report.overall.metrics[m].roc_auc.value;
    if (std::isnan(auc)) continue;
    if (best < 0 || auc > report.overall.metrics[best].roc_auc.value) {
      second = best;
      best = static_cast<int>(m);
    } else if (second < 0 || auc > report.overall.metrics[second].roc_auc.value) {
      second = static_cast<int>(m);
    }
  }
  if (best >= 0) report.winner = report.overall.metrics[best].metric;
  if (best >= 0 && second >= 0) {
    report.runner_up = report.overall.metrics[second].metric;
    std::vector<double> diff;
    const auto& rb = overall.auc_replicates[best];
    const auto& rs = overall.auc_replicates[second];
    for (size_t r = 0; r < rb.size(); ++r) diff.push_back(rb[r] - rs[r]);
    report.auc_margin = MakeInterval(report.overall.metrics[best].roc_auc.value -
                                         report.overall.metrics[second].roc_auc.value,
                                     diff, params.confidence);
  } else {
    report.auc_margin = Interval{kNaN, kNaN, kNaN, 0};
  }
  return report;
}

Interval WilsonInterval(int k, int n, double z) {
  Interval w;
  if (n <= 0 || k < 0 || k > n) {
    w.value = w.lo = w.hi = kNaN;
    return w;
  }
  const double p = double(k) / n, z2 = z * z;
  const double centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
  const double half = z / (1.0 + z2 / n) * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * double(n) * n));
  w.value = p;
  // The exact ends at k = 0 and k = n (the formula gives them up to rounding).
  w.lo = k == 0 ? 0.0 : std::max(0.0, centre - half);
  w.hi = k == n ? 1.0 : std::min(1.0, centre + half);
  return w;
}

namespace {

// One metric against the soft label on one (re)sample of items: Spearman and per-bin mean label.
struct SoftStats {
  double spearman = kNaN;
  std::vector<double> bin_means;
};

SoftStats EvaluateSoft(const std::vector<double>& values, const std::vector<double>& labels, const std::vector<int>& idx,
                       const std::vector<double>& bin_upper, int bins) {
  SoftStats s;
  std::vector<double> x, y;
  std::vector<double> sum(bins, 0.0);
  std::vector<int> count(bins, 0);
  for (int i : idx) {
    if (std::isnan(values[i])) continue;
    x.push_back(values[i]);
    y.push_back(labels[i]);
    const int b = BinOf(bin_upper, values[i]);
    sum[b] += labels[i];
    ++count[b];
  }
  s.spearman = SpearmanCorrelation(x, y);
  for (int b = 0; b < bins; ++b) s.bin_means.push_back(count[b] ? sum[b] / count[b] : kNaN);
  return s;
}

}  // namespace

std::vector<SoftLabelAgreement> ComputeSoftLabelAgreement(const std::vector<std::map<std::string, double>>& metrics,
                                                          const std::vector<double>& p_held,
                                                          const std::vector<std::string>& metric_names,
                                                          const AgreementParams& params, const std::string& group) {
  const int bins = std::max(1, params.reliability_bins);
  const size_t n = p_held.size();
  std::vector<std::vector<double>> columns(metric_names.size(), std::vector<double>(n, kNaN));
  std::vector<std::vector<double>> edges;
  std::vector<int> all(n);
  std::iota(all.begin(), all.end(), 0);
  for (size_t m = 0; m < metric_names.size(); ++m) {
    std::vector<double> present;
    for (size_t i = 0; i < n && i < metrics.size(); ++i) {
      auto it = metrics[i].find(metric_names[m]);
      if (it != metrics[i].end() && std::isfinite(it->second)) present.push_back(columns[m][i] = it->second);
    }
    edges.push_back(EqualCountEdges(std::move(present), bins));
  }
  // Paired bootstrap over the items: the same resamples serve every metric.
  std::mt19937_64 rng(params.seed ^ HashString("soft_labels/" + group));
  std::vector<std::vector<SoftStats>> reps(metric_names.size());
  std::vector<int> idx(n);
  for (int r = 0; r < params.bootstrap_samples && n > 0; ++r) {
    for (size_t k = 0; k < n; ++k) idx[k] = static_cast<int>(UniformIndex(rng(), n));
    for (size_t m = 0; m < metric_names.size(); ++m)
      reps[m].push_back(EvaluateSoft(columns[m], p_held, idx, edges[m], bins));
  }
  std::vector<SoftLabelAgreement> out;
  for (size_t m = 0; m < metric_names.size(); ++m) {
    SoftLabelAgreement a;
    a.metric = metric_names[m];
    const SoftStats point = EvaluateSoft(columns[m], p_held, all, edges[m], bins);
    std::vector<double> sp;
    for (const auto& s : reps[m]) sp.push_back(s.spearman);
    a.spearman = MakeInterval(point.spearman, sp, params.confidence);
    std::vector<std::vector<double>> in_bin(bins);
    for (size_t i = 0; i < n; ++i)
      if (!std::isnan(columns[m][i])) {
        ++a.n;
        in_bin[BinOf(edges[m], columns[m][i])].push_back(columns[m][i]);
      }
    for (int b = 0; b < bins; ++b) {
      if (in_bin[b].empty()) continue;
      SoftReliabilityBin rb;
      rb.n = static_cast<int>(in_bin[b].size());
      rb.metric_lo = *std::min_element(in_bin[b].begin(), in_bin[b].end());
      rb.metric_hi = *std::max_element(in_bin[b].begin(), in_bin[b].end());
      rb.metric_mean = Mean(in_bin[b]);
      std::vector<double> means;
      for (const auto& s : reps[m]) means.push_back(s.bin_means[b]);
      rb.mean_p_held = MakeInterval(point.bin_means[b], means, params.confidence);
      a.reliability.push_back(rb);
    }
    out.push_back(std::move(a));
  }
  return out;
}

nlohmann::json ToJson(const SoftLabelAgreement& a) {
  nlohmann::json bins = nlohmann::json::array();
  for (const auto& b : a.reliability)
    bins.push_back({{"metric_lo", Num(b.metric_lo)}, {"metric_hi", Num(b.metric_hi)}, {"metric_mean", Num(b.metric_mean)},
                    {"n", b.n}, {"mean_p_held", ToJson(b.mean_p_held)}});
  return {{"metric", a.metric}, {"n", a.n}, {"spearman_p_held", ToJson(a.spearman)}, {"reliability", bins}};
}

nlohmann::json ToJson(const Interval& i) {
  return {{"value", Num(i.value)}, {"ci95", {Num(i.lo), Num(i.hi)}}, {"valid_resamples", i.valid_resamples}};
}

nlohmann::json ToJson(const ConfusionTable& t) {
  return {{"threshold", Num(t.threshold)},
          {"predicted_held", t.predicted_held},
          {"predicted_not_held", t.predicted_not_held},
          {"rejected_held", t.rejected_held},
          {"rejected_not_held", t.rejected_not_held},
          {"accuracy", ToJson(t.accuracy)},
          {"precision", ToJson(t.precision)},
          {"negative_predictive_value", ToJson(t.negative_predictive)}};
}

nlohmann::json ToJson(const MetricAgreement& m) {
  nlohmann::json j;
  j["metric"] = m.metric;
  j["n"] = m.n;
  j["held"] = m.held;
  j["roc_auc"] = ToJson(m.roc_auc);
  j["spearman_empirical_epsilon"] = ToJson(m.spearman);
  j["spearman_n"] = m.spearman_n;
  j["roc"] = nlohmann::json::array();
  for (const auto& p : m.roc) j["roc"].push_back({Num(p.fpr), Num(p.tpr)});
  j["roc_band"] = nlohmann::json::array();
  for (const auto& p : m.roc_band) j["roc_band"].push_back({Num(p.fpr), Num(p.tpr_lo), Num(p.tpr_hi)});
  j["degenerate"] = m.degenerate;
  j["reliability"] = nlohmann::json::array();
  for (const auto& b : m.reliability)
    j["reliability"].push_back({{"metric_lo", Num(b.metric_lo)}, {"metric_hi", Num(b.metric_hi)},
                                {"metric_mean", Num(b.metric_mean)}, {"n", b.n}, {"held", b.held},
                                {"success_rate", ToJson(b.success_rate)}});
  j["table"] = ToJson(m.table);
  return j;
}

nlohmann::json ToJson(const AgreementGroup& g) {
  nlohmann::json j = {{"n", g.n}, {"held", g.held}, {"metrics", nlohmann::json::array()}};
  if (!g.group.empty()) j["object"] = g.group;
  for (const auto& m : g.metrics) j["metrics"].push_back(ToJson(m));
  return j;
}

nlohmann::json ToJson(const AgreementReport& r) {
  nlohmann::json j;
  j["overall"] = ToJson(r.overall);
  j["per_object"] = nlohmann::json::array();
  for (const auto& g : r.per_object) j["per_object"].push_back(ToJson(g));
  j["per_gripper"] = nlohmann::json::array();
  for (const auto& g : r.per_gripper) {
    nlohmann::json gj = ToJson(g);
    gj.erase("object");
    gj["gripper"] = g.group;
    j["per_gripper"].push_back(gj);
  }
  j["force_closure_only"] = ToJson(r.force_closure_only);
  j["force_closure_only"].erase("object");
  j["winner"] = r.winner;
  j["runner_up"] = r.runner_up;
  j["auc_margin"] = ToJson(r.auc_margin);
  j["force_closure"] = ToJson(r.force_closure);
  return j;
}

}  // namespace graspcheck
