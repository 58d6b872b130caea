// The grasp-quality metrics, listed once (docs/metrics.md). Every writer (grasps.json, trial
// records, the quality report, the Python columns), reader, statistic and ranking iterates over
// Metrics(). A new metric is a value below, a field of GraspQuality, its row and function in
// metrics.cpp, and its test.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include "planner/contact.h"
#include "planner/error.h"
#include "planner/mesh.h"

namespace graspcheck {

struct QualityParams;

enum class Metric { kEpsilon, kEpsilonInf, kVolume, kSigmaMin, kFacetCentrality };

struct GraspQuality {
  bool force_closure = false;   // origin strictly inside the L1 hull
  double epsilon = 0;           // Ferrari-Canny L1, dimensionless (forces in units of grip force)
  double epsilon_inf = 0;       // L-infinity: Minkowski sum of per-contact cone hulls (when epsilon_inf_computed)
  bool epsilon_inf_computed = false;  // force closure, asked for, and within kMaxEpsilonInfGroups (planner/quality.h)
  double volume = 0;            // 6-D volume of the L1 hull (when volume_computed)
  bool volume_computed = false; // asked for (compute_volume) and within kMaxVolumeWrenches (planner/quality.h)
  double sigma_min = 0;         // smallest singular value of the 6 x 3k grasp matrix
  double facet_centrality = 0;  // [0,1], 1 = every contact at its facet's centroid (seed's suggestion)
  int facet_contacts = 0;       // contacts whose facet was known (mesh given, triangle >= 0); 0 = no value
  int wrench_count = 0;         // columns of the primitive wrench matrix
};

// Where a metric's agreement table (2x2 against "held") splits the trials (docs/suite.md).
enum class MetricThreshold {
  kPositive,  // > 0: the metric is 0 exactly when the grasp is not force closure
  kMedian,    // above the median over the trials
};

// What a metric's own function sees. `quality` already holds force_closure and the metrics
// EvaluateGraspQuality computes itself (rows without a function).
struct MetricInput {
  const std::vector<Contact>& contacts;
  const QualityParams& params;
  const Eigen::Matrix<double, 6, Eigen::Dynamic>& wrenches;  // primitive wrenches, 6 x wrench_count
  const TriangleMesh* mesh_O;                                 // the contacts' mesh, or null
  const GraspQuality& quality;
};

struct MetricInfo {
  Metric id;
  const char* name;                // the key in every file, column and flag value
  double GraspQuality::*value;     // accessor: where the value lives (read and write)
  int sign;                        // +1: larger is better (ranking, ROC-AUC); -1: smaller is
  MetricThreshold threshold;
  bool needs_mesh;                 // needs the mesh the contacts lie on (reported null without it)
  bool QualityParams::*enabled;    // the switch that turns it on, nullptr: always computed
  const char* unit;                // "" when dimensionless
  const char* doc;                 // one line, as docs/metrics.md states it
  double (*compute)(const MetricInput&);  // nullptr: computed inside EvaluateGraspQuality
};

// Every metric, in the order of every file and report.
const std::vector<MetricInfo>& Metrics();
const MetricInfo& MetricRow(Metric m);
const char* MetricName(Metric m);
// nullptr for a name that is not a metric.
const MetricInfo* FindMetric(std::string_view name);
// Errors: kInvalidArgument naming the known metrics.
Expected<Metric> ParseMetric(const std::string& name);

// The value to rank by: larger is better (sign x value).
double RankingScore(const GraspQuality& q, Metric m);

// {"epsilon": ..., "epsilon_inf": ..., ...}: every metric's value.
nlohmann::json MetricsToJson(const GraspQuality& q);
// Reads every metric present in `j` (an object); absent ones are left as they are.
// Throws nlohmann::json::type_error for a value that is not a number (callers read in a try).
void MetricsFromJson(const nlohmann::json& j, GraspQuality* q);

}  // namespace graspcheck
