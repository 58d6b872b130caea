#include "planner/metrics.h"

#include <nlohmann/json.hpp>

#include "planner/quality.h"

namespace graspcheck {

const std::vector<MetricInfo>& Metrics() {
  // The order is the order of every file, column and report.
  static const std::vector<MetricInfo> rows = {
      {Metric::kEpsilon, "epsilon", &GraspQuality::epsilon, +1, MetricThreshold::kPositive, false, nullptr, "",
       "Ferrari-Canny L1: distance from the origin to the nearest facet of the primitive wrenches' hull", nullptr},
      {Metric::kEpsilonInf, "epsilon_inf", &GraspQuality::epsilon_inf, +1, MetricThreshold::kPositive, false,
       &QualityParams::compute_epsilon_inf, "", "L-infinity: the same distance for the Minkowski sum of per-contact cones",
       nullptr},
      {Metric::kVolume, "volume", &GraspQuality::volume, +1, MetricThreshold::kPositive, false,
       &QualityParams::compute_volume, "", "6-D volume of the primitive wrenches' hull", nullptr},
      {Metric::kSigmaMin, "sigma_min", &GraspQuality::sigma_min, +1, MetricThreshold::kMedian, false, nullptr, "",
       "smallest singular value of the 6 x 3k grasp matrix", nullptr},
      {Metric::kFacetCentrality, "facet_centrality", &GraspQuality::facet_centrality, +1, MetricThreshold::kMedian, true,
       nullptr, "", "mean over contacts of how near each lies to its facet's centroid, in [0, 1]", nullptr},
  };
  return rows;
}

const MetricInfo& MetricRow(Metric m) {
  for (const MetricInfo& row : Metrics())
    if (row.id == m) return row;
  return Metrics().front();  // unreachable: every Metric has a row (metrics_test)
}

const char* MetricName(Metric m) { return MetricRow(m).name; }

const MetricInfo* FindMetric(std::string_view name) {
  for (const MetricInfo& row : Metrics())
    if (name == row.name) return &row;
  return nullptr;
}

Expected<Metric> ParseMetric(const std::string& name) {
  if (const MetricInfo* row = FindMetric(name)) return row->id;
  std::string known;
  for (const MetricInfo& row : Metrics()) known += (known.empty() ? "" : ", ") + std::string(row.name);
  return MakeError(ErrorCode::kInvalidArgument, "unknown metric '" + name + "' (known: " + known + ")");
}

double RankingScore(const GraspQuality& q, Metric m) {
  const MetricInfo& row = MetricRow(m);
  return row.sign > 0 ? q.*row.value : -(q.*row.value);
}

nlohmann::json MetricsToJson(const GraspQuality& q) {
  nlohmann::json j = nlohmann::json::object();
  for (const MetricInfo& row : Metrics()) j[row.name] = q.*row.value;
  return j;
}

void MetricsFromJson(const nlohmann::json& j, GraspQuality* q) {
  for (const MetricInfo& row : Metrics())
    if (j.contains(row.name)) q->*row.value = j.at(row.name).get<double>();
}

}  // namespace graspcheck
