// planner/metrics.h: the one list of quality metrics. Every row is reachable by its enum value
// and its name, its accessor is its own field, files round-trip through it, its documentation is
// in docs/metrics.md, and its threshold convention holds on analytic grasps.
#include "planner/metrics.h"

#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "planner/file_io.h"
#include "planner/quality.h"

namespace graspcheck {
namespace {

Contact MakeContact(const Eigen::Vector3d& p, const Eigen::Vector3d& n_inward, int finger) {
  Contact c;
  c.p_OC_O = p;
  c.nhat_C_O = n_inward.normalized();
  c.finger = finger;
  return c;
}

// Two contacts pinching through the COM along x, half-width a (docs/metrics.md's soft pinch).
std::vector<Contact> Pinch(double a) { return {MakeContact({a, 0, 0}, {-1, 0, 0}, 0), MakeContact({-a, 0, 0}, {1, 0, 0}, 1)}; }

TEST(Metrics, EveryRowByEnumAndByNameOnce) {
  std::set<std::string> names;
  std::set<int> ids;
  for (size_t i = 0; i < Metrics().size(); ++i) {
    const MetricInfo& row = Metrics()[i];
    EXPECT_TRUE(names.insert(row.name).second) << row.name;
    EXPECT_TRUE(ids.insert(static_cast<int>(row.id)).second) << row.name;
    EXPECT_EQ(static_cast<int>(row.id), static_cast<int>(i)) << "rows are in enum order: " << row.name;
    EXPECT_EQ(&MetricRow(row.id), &row);
    EXPECT_EQ(FindMetric(row.name), &row);
    Expected<Metric> parsed = ParseMetric(row.name);
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, row.id);
    EXPECT_TRUE(row.sign == 1 || row.sign == -1) << row.name;
    EXPECT_GT(std::string(row.doc).size(), 10u) << row.name;
  }
  EXPECT_EQ(FindMetric("score"), nullptr);  // the ranking key, not a metric
  Expected<Metric> bad = ParseMetric("epsilom");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, ErrorCode::kInvalidArgument);
  for (const MetricInfo& row : Metrics()) EXPECT_NE(bad.error().message.find(row.name), std::string::npos);
}

// Each accessor is its own field: setting one row's value changes that row only.
TEST(Metrics, AccessorsAreDistinctFields) {
  for (const MetricInfo& row : Metrics()) {
    GraspQuality q;
    q.*row.value = 7.25;
    for (const MetricInfo& other : Metrics()) EXPECT_EQ(q.*other.value, &other == &row ? 7.25 : 0.0) << row.name << " / " << other.name;
  }
  GraspQuality q;
  q.epsilon = 1;
  q.facet_centrality = 2;
  EXPECT_EQ(q.*MetricRow(Metric::kEpsilon).value, 1);
  EXPECT_EQ(q.*MetricRow(Metric::kFacetCentrality).value, 2);
}

TEST(Metrics, JsonRoundTripEveryRow) {
  GraspQuality q;
  double v = 0.125;
  for (const MetricInfo& row : Metrics()) q.*row.value = (v *= 3.0);
  const nlohmann::json j = MetricsToJson(q);
  EXPECT_EQ(j.size(), Metrics().size());
  GraspQuality back;
  MetricsFromJson(nlohmann::json::parse(j.dump()), &back);
  for (const MetricInfo& row : Metrics()) {
    EXPECT_EQ(j.at(row.name).get<double>(), q.*row.value) << row.name;
    EXPECT_EQ(back.*row.value, q.*row.value) << row.name;
  }
  GraspQuality untouched;
  untouched.epsilon = 5;
  MetricsFromJson(nlohmann::json{{"sigma_min", 2.0}}, &untouched);  // absent: left as it is
  EXPECT_EQ(untouched.epsilon, 5);
  EXPECT_EQ(untouched.sigma_min, 2);
  EXPECT_THROW(MetricsFromJson(nlohmann::json{{"epsilon", "high"}}, &untouched), nlohmann::json::type_error);
}

TEST(Metrics, RankingScoreFollowsTheSign) {
  GraspQuality q;
  for (const MetricInfo& row : Metrics()) {
    q.*row.value = 0.5;
    EXPECT_EQ(RankingScore(q, row.id), row.sign * 0.5) << row.name;
  }
}

// The threshold convention: a kPositive metric is 0 exactly when the grasp is not force
// closure. Two hard contacts never are (they cannot resist torque about their line); the soft
// pinch is, with every kPositive metric > 0.
TEST(Metrics, PositiveThresholdMetricsAreZeroExactlyWithoutForceClosure) {
  QualityParams params;
  params.rho = 0.05;
  params.mu = 0.5;
  Expected<GraspQuality> hard = EvaluateGraspQuality(Pinch(0.03), params);
  params.model = ContactModel::kSoftFinger;
  Expected<GraspQuality> soft = EvaluateGraspQuality(Pinch(0.03), params);
  ASSERT_TRUE(hard.ok() && soft.ok());
  ASSERT_FALSE(hard->force_closure);
  ASSERT_TRUE(soft->force_closure);
  int positive = 0;
  for (const MetricInfo& row : Metrics()) {
    if (row.threshold != MetricThreshold::kPositive) continue;
    ++positive;
    EXPECT_EQ(*hard.*row.value, 0.0) << row.name;
    EXPECT_GT(*soft.*row.value, 0.0) << row.name;
  }
  EXPECT_GE(positive, 1);
}

// docs/metrics.md documents every metric under a heading that names its key.
TEST(Metrics, EveryRowIsDocumented) {
  auto doc = ReadFile(std::string(GRASPCHECK_SOURCE_DIR) + "/docs/metrics.md");
  ASSERT_TRUE(doc.ok());
  for (const MetricInfo& row : Metrics()) {
    const std::string key = std::string("(`") + row.name + "`";
    EXPECT_NE(doc->find(key), std::string::npos) << "docs/metrics.md has no heading for " << row.name;
  }
}

}  // namespace
}  // namespace graspcheck
