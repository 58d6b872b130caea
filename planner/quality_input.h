// The input of `graspcheck quality`: contacts and the wrench-space parameters, as JSON
// ({"mu", "edges", "com", "rho", "model", "torsional", "contacts": [{"position", "normal",
// "finger", "weight"}]}; metres, inward normals; docs/metrics.md), and its report.
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "planner/contact.h"
#include "planner/error.h"
#include "planner/quality.h"

namespace graspcheck {

// A contacts file larger than this is refused before it is parsed (kLimitExceeded): 1000
// contacts (kMaxQualityContacts) take ~200 kB, and a 51 MB file took 2.2 GB to parse and evaluate.
constexpr size_t kMaxContactsFileBytes = size_t{16} << 20;

struct QualityInput {
  QualityParams params;
  std::vector<Contact> contacts;
};

// Required: mu, com, rho, contacts (each with position and normal). Defaults: edges 8, the
// table's contact model (planner/settings.h: soft), torsional 0.01 m, finger = contact index,
// weight 1. Errors: kInvalidArgument / kNonFiniteValue naming the field.
Expected<QualityInput> QualityInputFromJson(const nlohmann::json& j);

// The printed report: force_closure, every metric (planner/metrics.h; null when not computed: switched off, beyond
// kMaxEpsilonInfGroups / kMaxVolumeWrenches, or needing the mesh),
// wrench_count, epsilon_method and the parameters used.
nlohmann::ordered_json QualityReportJson(const QualityInput& in, const GraspQuality& q);

}  // namespace graspcheck
