#include "validation/statistics.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace graspcheck {
namespace {

// Exact rational results computed by hand; only floating-point rounding separates them.
constexpr double kExact = 1e-12;
// Published Fisher p-values (R fisher.test) are printed to 7 significant digits.
constexpr double kPublished = 1e-6;

TEST(AverageRanks, TiesShareTheMeanRank) {
  const std::vector<double> r = AverageRanks({10, 20, 20, 30, 5});
  const std::vector<double> expected = {2, 3.5, 3.5, 5, 1};
  ASSERT_EQ(r.size(), expected.size());
  for (size_t i = 0; i < r.size(); ++i) EXPECT_DOUBLE_EQ(r[i], expected[i]);
}

TEST(RocAuc, KnownCases) {
  // scikit-learn's documented example: AUC 0.75.
  EXPECT_NEAR(RocAuc({0.1, 0.4, 0.35, 0.8}, {false, false, true, true}), 0.75, kExact);
  EXPECT_NEAR(RocAuc({1, 2, 3, 4}, {false, false, true, true}), 1.0, kExact);
  EXPECT_NEAR(RocAuc({1, 2, 3, 4}, {true, true, false, false}), 0.0, kExact);
  EXPECT_NEAR(RocAuc({1, 1, 1, 1}, {true, false, true, false}), 0.5, kExact);
  EXPECT_TRUE(std::isnan(RocAuc({1, 2}, {true, true})));
}

TEST(RocAuc, EqualsAreaUnderTheCurve) {
  std::mt19937_64 rng(5);
  std::vector<double> s;
  std::vector<bool> l;
  for (int i = 0; i < 200; ++i) {
    s.push_back(double(rng() % 17));  // many ties
    l.push_back(rng() % 3 == 0);
  }
  const auto curve = RocCurve(s, l);
  double area = 0;  // trapezoids: ties count half, as in Mann-Whitney
  for (size_t i = 1; i < curve.size(); ++i)
    area += (curve[i].fpr - curve[i - 1].fpr) * 0.5 * (curve[i].tpr + curve[i - 1].tpr);
  EXPECT_NEAR(area, RocAuc(s, l), kExact);
  EXPECT_DOUBLE_EQ(curve.front().fpr, 0.0);
  EXPECT_DOUBLE_EQ(curve.back().tpr, 1.0);
  EXPECT_DOUBLE_EQ(curve.back().fpr, 1.0);
}

TEST(Spearman, KnownCases) {
  EXPECT_NEAR(SpearmanCorrelation({1, 2, 3, 4, 5}, {2, 4, 8, 16, 32}), 1.0, kExact);  // monotone
  EXPECT_NEAR(SpearmanCorrelation({1, 2, 3, 4, 5}, {5, 4, 3, 2, 1}), -1.0, kExact);
  // Without ties: 1 - 6 sum d^2 / (n (n^2 - 1)); ranks y = 2,1,4,3,5 -> sum d^2 = 4 -> 0.8.
  EXPECT_NEAR(SpearmanCorrelation({1, 2, 3, 4, 5}, {20, 10, 40, 30, 50}), 0.8, kExact);
  EXPECT_TRUE(std::isnan(SpearmanCorrelation({1, 2, 3}, {7, 7, 7})));
}

TEST(Fisher, PublishedValues) {
  // Fisher's tea-tasting table: two-sided p = 0.4857143 (= 34/70).
  EXPECT_NEAR(FisherExactTwoSided(3, 1, 1, 3), 34.0 / 70.0, kPublished);
  // R: fisher.test(matrix(c(1, 11, 9, 3), 2)) gives p = 0.002759.
  EXPECT_NEAR(FisherExactTwoSided(1, 9, 11, 3), 0.002759, kPublished * 10);
  EXPECT_NEAR(FisherExactTwoSided(5, 5, 5, 5), 1.0, kExact);
  EXPECT_NEAR(FisherExactTwoSided(0, 0, 0, 0), 1.0, kExact);
}

TEST(Quantile, LinearInterpolation) {
  const std::vector<double> v = {1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(SortedQuantile(v, 0.0), 1);
  EXPECT_DOUBLE_EQ(SortedQuantile(v, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(SortedQuantile(v, 1.0), 4);
}

TEST(UniformIndex, StaysInRangeAndCoversIt) {
  std::mt19937_64 rng(1);
  std::vector<int> hits(7, 0);
  for (int i = 0; i < 7000; ++i) {
    const uint64_t k = UniformIndex(rng(), 7);
    ASSERT_LT(k, 7u);
    ++hits[k];
  }
  for (int h : hits) EXPECT_GT(h, 800);  // expected 1000 each; 800 is > 6 sigma below
}

std::vector<AgreementSample> Synthetic(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<AgreementSample> out;
  for (int i = 0; i < n; ++i) {
    AgreementSample s;
    s.group = i % 2 ? "mug" : "box";
    s.gripper = i % 3 ? "jaw" : "franka";
    const double u = double(rng() >> 11) / double(1ull << 53);
    s.held_all = u > 0.5;
    s.metrics["good"] = u;                                  // perfectly ordered with the outcome
    s.metrics["noise"] = double(rng() >> 11) / double(1ull << 53);  // unrelated
    s.empirical_epsilon = u * 0.3;
    s.predicted_force_closure = u > 0.3;
    out.push_back(s);
  }
  return out;
}

TEST(Agreement, FindsThePredictiveMetricWithASignificantMargin) {
  const auto samples = Synthetic(200, 3);
  AgreementParams params;
  params.bootstrap_samples = 300;
  const AgreementReport r = ComputeAgreement(samples, {"noise", "good"}, params);
  EXPECT_EQ(r.winner, "good");
  EXPECT_EQ(r.runner_up, "noise");
  EXPECT_NEAR(r.overall.metrics[1].roc_auc.value, 1.0, kExact);
  EXPECT_NEAR(r.overall.metrics[1].spearman.value, 1.0, kExact);
  EXPECT_GT(r.auc_margin.lo, 0.0);
  const auto& noise = r.overall.metrics[0].roc_auc;
  EXPECT_LE(noise.lo, noise.value);
  EXPECT_GE(noise.hi, noise.value);
  EXPECT_LT(noise.lo, 0.5 + 0.1);  // an unrelated metric's interval reaches near chance
  ASSERT_EQ(r.per_object.size(), 2u);
  EXPECT_EQ(r.per_object[0].group, "box");
  EXPECT_EQ(r.per_object[0].n + r.per_object[1].n, 200);
  // 2x2 of predicted force closure: every u > 0.5 also has u > 0.3, so none held unpredicted.
  EXPECT_EQ(r.force_closure.rejected_held, 0);
  EXPECT_EQ(r.force_closure.predicted_held + r.force_closure.predicted_not_held +
                r.force_closure.rejected_held + r.force_closure.rejected_not_held, 200);
  // Reliability of the good metric: monotone success rate across equal-count bins.
  const auto& bins = r.overall.metrics[1].reliability;
  ASSERT_EQ(bins.size(), 5u);
  int total = 0;
  for (size_t b = 0; b < bins.size(); ++b) {
    total += bins[b].n;
    if (b > 0) {
      EXPECT_GE(bins[b].success_rate.value, bins[b - 1].success_rate.value);
    }
  }
  EXPECT_EQ(total, 200);
  EXPECT_DOUBLE_EQ(bins.front().success_rate.value, 0.0);
  EXPECT_DOUBLE_EQ(bins.back().success_rate.value, 1.0);
}

TEST(Agreement, SameSeedSameBitsOtherSeedOtherIntervals) {
  const auto samples = Synthetic(120, 9);
  AgreementParams p;
  p.bootstrap_samples = 200;
  const auto a = ToJson(ComputeAgreement(samples, {"good", "noise"}, p)).dump();
  const auto b = ToJson(ComputeAgreement(samples, {"good", "noise"}, p)).dump();
  EXPECT_EQ(a, b);
  // Any thread count gives the same bits (every group has its own generator).
  for (int threads : {2, 3, 8}) {
    p.threads = threads;
    EXPECT_EQ(ToJson(ComputeAgreement(samples, {"good", "noise"}, p)).dump(), a) << threads << " threads";
  }
  p.threads = 1;
  p.seed += 1;
  const auto c = ToJson(ComputeAgreement(samples, {"good", "noise"}, p)).dump();
  EXPECT_NE(a, c);
}

TEST(Agreement, UndefinedWithoutBothOutcomes) {
  auto samples = Synthetic(30, 2);
  for (auto& s : samples) s.held_all = true;
  const AgreementReport r = ComputeAgreement(samples, {"good"}, {});
  EXPECT_TRUE(std::isnan(r.overall.metrics[0].roc_auc.value));
  EXPECT_TRUE(r.winner.empty());
}

TEST(Agreement, RocBandBracketsTheCurveAndNarrowsWithMoreTrials) {
  AgreementParams params;
  params.bootstrap_samples = 300;
  double width_small = 0, width_large = 0;
  for (int n : {60, 600}) {
    const AgreementReport r = ComputeAgreement(Synthetic(n, 5), {"noise"}, params);
    const MetricAgreement& m = r.overall.metrics[0];
    ASSERT_EQ(m.roc_band.size(), static_cast<size_t>(kRocBandPoints));
    EXPECT_DOUBLE_EQ(m.roc_band.front().fpr, 0.0);
    EXPECT_DOUBLE_EQ(m.roc_band.back().fpr, 1.0);
    EXPECT_DOUBLE_EQ(m.roc_band.back().tpr_lo, 1.0);  // every resampled curve ends at (1, 1)
    double width = 0;
    for (const auto& b : m.roc_band) {
      EXPECT_LE(b.tpr_lo, b.tpr_hi);
      width += b.tpr_hi - b.tpr_lo;
    }
    // The point curve's step value at fpr 0.5 lies inside the band there.
    double tpr_half = 0;
    for (const auto& p : m.roc)
      if (p.fpr <= 0.5) tpr_half = p.tpr;
    const auto& mid = m.roc_band[kRocBandPoints / 2];
    EXPECT_GE(tpr_half, mid.tpr_lo - 1e-12);
    EXPECT_LE(tpr_half, mid.tpr_hi + 1e-12);
    (n == 60 ? width_small : width_large) = width;
  }
  // The interval shrinks like 1/sqrt(n): ten times the trials, about a third of the width.
  EXPECT_LT(width_large, 0.5 * width_small);
}

TEST(Agreement, PerGripperForceClosureOnlyAndDegenerateMetrics) {
  auto samples = Synthetic(200, 4);
  for (auto& s : samples) s.metrics["always"] = 1.0 + s.metrics["noise"];  // > 0 for every trial
  AgreementParams params;
  params.bootstrap_samples = 100;
  const AgreementReport r = ComputeAgreement(samples, {"good", "always"}, params);
  ASSERT_EQ(r.per_gripper.size(), 2u);
  EXPECT_EQ(r.per_gripper[0].group, "franka");
  EXPECT_EQ(r.per_gripper[1].group, "jaw");
  EXPECT_EQ(r.per_gripper[0].n + r.per_gripper[1].n, 200);
  int fc = 0;
  for (const auto& s : samples) fc += s.predicted_force_closure;
  EXPECT_EQ(r.force_closure_only.n, fc);
  // Held needs u > 0.5 and force closure u > 0.3: among the predicted, "good" still ranks perfectly.
  EXPECT_NEAR(r.force_closure_only.metrics[0].roc_auc.value, 1.0, kExact);
  // "always" uses the median threshold, so it is not degenerate; one that is > 0 everywhere
  // with a zero threshold (volume) is.
  EXPECT_FALSE(r.overall.metrics[1].degenerate);
  for (auto& s : samples) s.metrics["volume"] = s.metrics["always"];
  const AgreementReport v = ComputeAgreement(samples, {"volume"}, params);
  EXPECT_TRUE(v.overall.metrics[0].degenerate);
  EXPECT_EQ(v.overall.metrics[0].table.rejected_held + v.overall.metrics[0].table.rejected_not_held, 0);
  const auto j = ToJson(v);
  EXPECT_TRUE(j["overall"]["metrics"][0]["degenerate"].get<bool>());
  EXPECT_EQ(j["per_gripper"][0]["gripper"], "franka");
  EXPECT_EQ(j["force_closure_only"]["n"], fc);
}

}  // namespace
}  // namespace graspcheck
