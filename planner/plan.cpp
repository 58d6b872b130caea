#include "planner/plan.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <optional>
#include <thread>

#include "planner/collision.h"
#include "planner/contacts.h"
#include "planner/mass_properties_robust.h"
#include "planner/mesh_io.h"
#include "planner/reachability.h"
#include "planner/sampling.h"

namespace graspcheck {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

// Pads are checked against the object backed off this far from their first touch: at the
// touch itself they meet the surface by construction, 0.2 mm back they must be clear.
constexpr double kPrismaticBackoff = 2e-4;  // m
constexpr double kRevoluteBackoff = 4e-3;   // rad (0.2 mm at a 5 cm finger)
// A closing squeezes the object (it fits between the fingers) when every contact's inward
// normal is within this of the line to the other fingers' contacts: the pads push into the
// surface more than along it. (A 200 mm ball pinched at its rim by an 80 mm hand: 66 deg.)
constexpr double kSqueezeAngle = 0.7853981633974483;  // rad, 45 deg

// Everything PlanGrasps needs besides the problem's plain data, in the object frame O.
struct CollisionCache {
  MeshBvh object_O;
  std::vector<MeshBvh> obstacles_O;
  std::vector<std::string> obstacle_names;
  bool has_table = false;
  Vector3d table_n_O = Vector3d::UnitZ();  // plane n . p = offset, object side positive
  double table_offset_O = 0;
  GripperCollision gripper;
  GripperConfiguration q_open;
  Vector3d p_GCentre_G = Vector3d::Zero();
  std::optional<ArmChain> arm;
};

const CollisionCache& Cache(const PlanningProblem& p) { return *static_cast<const CollisionCache*>(p.collision_cache.get()); }

std::string ElementName(const GripperModel& model, const GripperCollision& gc, int e) {
  return model.links[gc.elements[e].link].name;
}

// The hand (links at q) against the table and obstacles; `object` adds the object check.
// Returns "" when clear, else what collided.
std::string CheckHand(const PlanningProblem& problem, const std::vector<Isometry3d>& X_GL, const Isometry3d& X_OG,
                      double margin, bool check_object, bool pads_backed_off) {
  const CollisionCache& cache = Cache(problem);
  const GripperModel& model = *problem.gripper;
  for (size_t e = 0; e < cache.gripper.elements.size(); ++e) {
    const auto& el = cache.gripper.elements[e];
    const Isometry3d X_OGeo = X_OG * X_GL[el.link] * el.X_LGeo;
    if (cache.has_table && MinHeightAbovePlane(el.bvh_Geo, X_OGeo, cache.table_n_O, cache.table_offset_O) < margin) {
      return ElementName(model, cache.gripper, static_cast<int>(e)) + " hits the table";
    }
    for (size_t o = 0; o < cache.obstacles_O.size(); ++o) {
      if (MeshesWithin(cache.obstacles_O[o], el.bvh_Geo, X_OGeo, margin, true)) {
        return ElementName(model, cache.gripper, static_cast<int>(e)) + " hits obstacle " + cache.obstacle_names[o];
      }
    }
    if (check_object) {
      const bool is_pad = cache.gripper.link_finger[el.link] >= 0;
      // Pads rest on the object at the grasp; they are checked backed off with no margin.
      const double m = is_pad && pads_backed_off ? 0.0 : margin;
      if (MeshesWithin(cache.object_O, el.bvh_Geo, X_OGeo, m, true)) {
        return ElementName(model, cache.gripper, static_cast<int>(e)) + " penetrates the object";
      }
    }
  }
  return "";
}

// Sweeps the open hand from the pregrasp pose along the approach to the grasp pose.
std::string CheckApproach(const PlanningProblem& problem, const std::vector<Isometry3d>& X_GL, const Isometry3d& X_OPre,
                          const Vector3d& a_O, double distance) {
  const CollisionCache& cache = Cache(problem);
  const GripperModel& model = *problem.gripper;
  for (size_t e = 0; e < cache.gripper.elements.size(); ++e) {
    const auto& el = cache.gripper.elements[e];
    const Isometry3d X_OGeo = X_OPre * X_GL[el.link] * el.X_LGeo;
    for (size_t o = 0; o < cache.obstacles_O.size(); ++o) {
      if (SweepMesh(cache.obstacles_O[o], el.bvh_Geo, X_OGeo, a_O, distance).hit) {
        return ElementName(model, cache.gripper, static_cast<int>(e)) + " sweeps through obstacle " + cache.obstacle_names[o] +
               " on the approach";
      }
    }
  }
  return "";
}

struct Evaluation {
  GraspCandidate candidate;
  std::string contact_failure;
};

void EvaluateAtPose(const PlanningProblem& problem, const MeshBvh& target_O, const PlanParams& params,
                    const QualityParams& quality, const TriangleMesh& target_mesh, Evaluation* ev);

// The metric parameters a plan uses: mu <= 0 is the gripper's friction, rho <= 0 the problem's,
// the whole object's COM.
QualityParams ResolvedQuality(const PlanningProblem& problem, const PlanParams& params) {
  QualityParams quality = params.quality;
  if (!(quality.mu > 0)) quality.mu = problem.gripper->profile.friction;
  if (!(quality.rho > 0)) quality.rho = problem.rho;
  quality.p_OScm_O = problem.object_mass.p_OScm_O;
  quality.compute_volume = params.compute_volume;
  return quality;
}

Evaluation EvaluateCandidate(const PlanningProblem& problem, const MeshBvh& target_O, const MassProperties& target_mass,
                             const PrincipalExtent& extent, const SamplingParams& sampling, const PlanParams& params,
                             const QualityParams& quality, const TriangleMesh& target_mesh, int component, int id) {
  const CollisionCache& cache = Cache(problem);
  const GripperModel& model = *problem.gripper;
  Evaluation ev;
  GraspCandidate& c = ev.candidate;
  c.id = id;
  c.component = component;
  c.q_open = cache.q_open;
  c.q_grasp = cache.q_open;
  const GraspFrame frame = SampleGraspFrame(target_mass, extent, sampling, id);
  double stopped_short = 0;
  c.X_OG = PlaceOnApproach(model, cache.gripper, cache.q_open, cache.p_GCentre_G, cache.object_O, frame,
                           std::max(params.approach_clearance, params.collision_margin), &stopped_short);
  if (params.max_stop_short >= 0 && stopped_short > params.max_stop_short) {
    // The sampled frame is where the hand cannot be: it would hit the object before getting there.
    c.filters.collision = Verdict::kFail;  // contacts stay not evaluated: the hand never got there
    c.filters.reason = "collision: the open hand stops " + std::to_string(stopped_short * 1000) +
                       " mm short of the sampled grasp centre (it would hit the object)";
    return ev;
  }
  EvaluateAtPose(problem, target_O, params, quality, target_mesh, &ev);
  return ev;
}

// Filters and metrics of ev->candidate at its pose X_OG (id, component, q_open set).
void EvaluateAtPose(const PlanningProblem& problem, const MeshBvh& target_O, const PlanParams& params,
                    const QualityParams& quality, const TriangleMesh& target_mesh, Evaluation* evaluation) {
  const CollisionCache& cache = Cache(problem);
  const GripperModel& model = *problem.gripper;
  Evaluation& ev = *evaluation;
  GraspCandidate& c = ev.candidate;
  const int id = c.id;

  // 1. Contacts: close the fingers onto the target.
  const ClosureResult closure = CloseFingers(model, cache.gripper, target_O, c.X_OG, cache.q_open);
  c.q_grasp = closure.q_grasp;
  c.opening = closure.opening;
  c.contacts = quality.model == ContactModel::kPatch ? closure.patch_contacts : closure.point_contacts;
  if (!closure.all_touched) {
    c.filters.contacts = Verdict::kFail;
    c.filters.reason = "contacts: " + closure.reason;
    ev.contact_failure = closure.reason;
    return;
  }
  c.filters.contacts = Verdict::kPass;

  // 2. Collision: pregrasp, approach and grasp, against object, table and obstacles.
  const Vector3d a_O = c.X_OG.linear() * model.profile.approach_G.normalized();
  Isometry3d X_OPre = c.X_OG;
  X_OPre.translation() -= a_O * model.profile.pregrasp_distance;
  const auto X_GL_open = ComputeLinkPoses(model, cache.q_open);
  GripperConfiguration q_check = c.q_grasp;
  for (size_t f = 0; f < model.profile.fingers.size(); ++f) {
    const int j = model.profile.fingers[f].joint_index;
    const double back = model.joints[j].type == GripperJoint::Type::kPrismatic ? kPrismaticBackoff : kRevoluteBackoff;
    const double q_open_j = cache.q_open[j];
    const double dq = c.q_grasp[j] - q_open_j;
    const double q_b = std::abs(dq) <= back ? q_open_j : c.q_grasp[j] - std::copysign(back, dq);
    SetFingerValue(model, cache.gripper, static_cast<int>(f), q_b, &q_check);
  }
  const auto X_GL_grasp = ComputeLinkPoses(model, q_check);
  std::string hit = CheckHand(problem, X_GL_open, X_OPre, params.collision_margin, true, false);
  if (!hit.empty()) hit = "pregrasp: " + hit;
  if (hit.empty()) {
    hit = CheckApproach(problem, X_GL_open, X_OPre, a_O, model.profile.pregrasp_distance);
    if (!hit.empty()) hit = "approach: " + hit;
  }
  if (hit.empty()) {
    hit = CheckHand(problem, X_GL_open, c.X_OG, params.collision_margin, false, false);
    if (!hit.empty()) hit = "grasp (open): " + hit;
  }
  if (hit.empty()) {
    hit = CheckHand(problem, X_GL_grasp, c.X_OG, params.collision_margin, true, true);
    if (!hit.empty()) hit = "grasp (closed): " + hit;
  }
  if (!hit.empty()) {
    c.filters.collision = Verdict::kFail;
    c.filters.reason = "collision: " + hit;
    return;
  }
  c.filters.collision = Verdict::kPass;

  // 3. Reachability: IK for the palm pose, when an arm is given.
  if (cache.arm) {
    const Arm& arm = *problem.scene.arm;
    const Isometry3d X_BaseTip = arm.X_WBase.inverse() * problem.scene.X_WO * c.X_OG * arm.X_TipG.inverse();
    IkParams ik;
    ik.seed = MixSeed(params.seed ^ 0xA5A5A5A5A5A5A5A5ull, static_cast<uint64_t>(id));
    const IkResult r = SolveIk(*cache.arm, X_BaseTip, ik);
    if (!r.success) {
      c.filters.reachability = Verdict::kFail;
      c.filters.reason = "reachability: no IK solution within joint limits (best " + std::to_string(r.position_error * 1000) +
                         " mm, " + std::to_string(r.orientation_error) + " rad)";
      return;
    }
    c.filters.reachability = Verdict::kPass;
  } else {
    c.filters.reachability = Verdict::kSkipped;
  }

  // 4. Force closure and every metric.
  auto q = EvaluateGraspQuality(c.contacts, quality, &target_mesh);
  if (!q) {
    c.filters.force_closure = Verdict::kFail;
    c.filters.reason = "force closure: " + q.error().message;
    return;
  }
  c.quality = *q;
  c.filters.force_closure = q->force_closure ? Verdict::kPass : Verdict::kFail;
  if (!q->force_closure) c.filters.reason = "force closure: origin not strictly inside the wrench hull";
  c.score = RankingScore(c.quality, params.ranking_metric);
}

}  // namespace

void RemoveDuplicateGrasps(double distance, double angle, std::vector<GraspCandidate>* ranked, FilterCounts* counts) {
  if (!(distance > 0)) return;
  std::vector<GraspCandidate> kept;
  kept.reserve(ranked->size());
  std::vector<size_t> feasible;  // indices into kept
  // |cos(theta / 2)| of the relative rotation, compared with the quaternions' dot product.
  const double min_cos_half = std::cos(0.5 * std::min(angle, M_PI));
  for (auto& c : *ranked) {
    bool duplicate = false;
    if (c.filters.feasible()) {
      const Eigen::Quaterniond q(c.X_OG.linear());
      for (size_t k : feasible) {
        const GraspCandidate& b = kept[k];
        if ((b.X_OG.translation() - c.X_OG.translation()).norm() > distance) continue;
        if (std::abs(Eigen::Quaterniond(b.X_OG.linear()).dot(q)) >= min_cos_half) {
          duplicate = true;
          break;
        }
      }
    }
    if (duplicate) {
      counts->duplicates++;
      counts->feasible--;
      continue;
    }
    if (c.filters.feasible()) feasible.push_back(kept.size());
    kept.push_back(std::move(c));
  }
  *ranked = std::move(kept);
}

PlanParams SeedFramePlanParams(PlanParams base) {
  base.position_sigma = 0;
  base.position_sigma_rel = 0.03;
  base.max_stop_short = 0.005;
  return base;
}

Expected<PlanningProblem> MakePlanningProblem(const Scene& scene, const LoadOptions& load_options) {
  PlanningProblem problem;
  problem.scene = scene;
  LoadOptions lo = load_options;
  lo.scale *= scene.object_scale;
  if (!std::isfinite(lo.scale) || lo.scale <= 0) return MakeError(ErrorCode::kInvalidArgument, "scale must be positive");
  auto loaded = LoadMesh(scene.object_path, lo);
  if (!loaded) return loaded.error();
  problem.object_O = std::move(loaded->mesh);
  for (const auto& r : loaded->report.repairs) problem.warnings.push_back("mesh repair: " + r);
  for (const auto& w : loaded->report.warnings) problem.warnings.push_back("mesh: " + w);
  // Open or non-manifold scans: hole-filled or convex-hull mass properties, with a warning.
  std::vector<std::string> mass_warnings;
  auto mass = ComputeMassPropertiesRobust(problem.object_O, &mass_warnings);
  if (!mass) return mass.error();
  for (const auto& w : mass_warnings) problem.warnings.push_back("mass properties: " + w);
  problem.object_mass = mass->mass;
  for (const auto& v : problem.object_O.vertices) problem.rho = std::max(problem.rho, (v - problem.object_mass.p_OScm_O).norm());
  problem.object_name = scene.name.empty() ? std::string("object") : scene.name;
  problem.mesh_hash = HashMesh(problem.object_O);

  auto gripper = LoadGripper(scene.gripper.empty() ? std::string("parallel_jaw") : scene.gripper);
  if (!gripper) return gripper.error();
  problem.gripper = std::make_shared<const GripperModel>(std::move(gripper).value());
  for (const auto& w : problem.gripper->warnings) problem.warnings.push_back("gripper: " + w);

  auto cache = std::make_shared<CollisionCache>();
  cache->object_O = BuildBvh(problem.object_O);
  const Isometry3d X_OW = scene.X_WO.inverse();
  for (const auto& ob : scene.obstacles) {
    cache->obstacles_O.push_back(BuildBvh(TransformMesh(ob.mesh_B, X_OW * ob.X_WB)));
    cache->obstacle_names.push_back(ob.name);
  }
  cache->has_table = scene.has_table;
  if (scene.has_table) {
    const Vector3d n_W = Vector3d::UnitZ();
    cache->table_n_O = scene.X_WO.linear().transpose() * n_W;
    cache->table_offset_O = scene.table_height - n_W.dot(scene.X_WO.translation());
  }
  cache->gripper = BuildGripperCollision(*problem.gripper);
  for (size_t f = 0; f < problem.gripper->profile.fingers.size(); ++f) {
    bool has_pad = false;
    for (const auto& el : cache->gripper.elements) has_pad |= cache->gripper.link_finger[el.link] == static_cast<int>(f);
    if (!has_pad) {
      return MakeError(ErrorCode::kInvalidProfile, "finger " + problem.gripper->profile.fingers[f].joint + " of gripper " +
                                                       problem.gripper->profile.name + " has no pad collision geometry");
    }
  }
  if (problem.gripper->profile.fingers.empty()) {
    return MakeError(ErrorCode::kInvalidProfile, "gripper " + problem.gripper->profile.name + " has no fingers");
  }
  cache->q_open = OpenConfiguration(*problem.gripper);
  ApplyMimic(*problem.gripper, &cache->q_open);
  cache->p_GCentre_G = GraspCentre_G(*problem.gripper, cache->gripper, cache->q_open);
  if (scene.arm) {
    auto chain = LoadArmChain(scene.arm->urdf_path, scene.arm->base_link, scene.arm->tip_link);
    if (!chain) return MakeError(chain.error().code, "arm: " + chain.error().message);
    cache->arm = std::move(chain).value();
  } else {
    problem.warnings.push_back("reachability skipped: the scene gives no arm");
  }
  problem.collision_cache = cache;
  return problem;
}

PlanResult PlanGrasps(const PlanningProblem& problem, const PlanTarget& target, const PlanParams& params) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult result;
  result.component = target.component;
  const CollisionCache& cache = Cache(problem);
  const TriangleMesh& target_mesh = target.target_mesh_O ? *target.target_mesh_O : problem.object_O;
  const bool whole = &target_mesh == &problem.object_O;
  MeshBvh own_target;
  if (!whole) own_target = BuildBvh(target_mesh);
  const MeshBvh& target_bvh = whole ? cache.object_O : own_target;
  // A default-constructed target mass (zero volume) means "the whole object's".
  const MassProperties& target_mass = target.target_mass.volume > 0 ? target.target_mass : problem.object_mass;
  const PrincipalExtent extent = ComputePrincipalExtent(target_mesh, target_mass);

  const QualityParams quality = ResolvedQuality(problem, params);

  SamplingParams sampling;
  sampling.seed = params.seed;
  sampling.position_sigma = params.position_sigma;
  sampling.position_sigma_rel = params.position_sigma_rel;

  const int n = std::max(0, params.candidates);
  std::vector<Evaluation> evals(n);
  std::atomic<int> next{0};
  if (params.progress) params.progress->generated += n;
  auto worker = [&]() {
    for (int i = next++; i < n; i = next++) {
      evals[i] = EvaluateCandidate(problem, target_bvh, target_mass, extent, sampling, params, quality, target_mesh,
                                   target.component, i);
      if (params.progress) ++params.progress->screened;
    }
  };
  const int threads = std::max(1, std::min(params.threads, std::max(1, n)));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();

  FilterCounts& counts = result.counts;
  counts.generated = n;
  int contact_misses = 0;
  for (auto& ev : evals) {
    const auto& f = ev.candidate.filters;
    if (f.contacts == Verdict::kFail) {
      counts.contacts_failed++;
      if (ev.contact_failure.find("closes without touching") != std::string::npos ||
          ev.contact_failure.find("overlaps the object at the open") != std::string::npos) {
        contact_misses++;
      }
    }
    if (f.collision == Verdict::kFail) counts.collision_failed++;
    if (f.reachability == Verdict::kFail) counts.reachability_failed++;
    if (f.reachability == Verdict::kSkipped) counts.reachability_skipped++;
    if (f.force_closure == Verdict::kFail) counts.force_closure_failed++;
    if (f.feasible()) counts.feasible++;
    result.candidates.push_back(std::move(ev.candidate));
  }
  // Too small: no feasible grasp, the target is wider than the hand opens along every principal
  // axis, and no closing squeezed it: pinching the rim of a big ball touches it only where its
  // surface turns away (normals steeper than kSqueezeAngle from the line to the opposite
  // fingers), while a bottle whose neck fits is squeezed somewhere even when nothing holds.
  bool squeezed = false;
  for (const auto& c : result.candidates) {
    if (c.filters.contacts != Verdict::kPass || squeezed) continue;
    bool all = !c.contacts.empty();
    for (const auto& k : c.contacts) {
      Vector3d others = Vector3d::Zero();
      int count = 0;
      for (const auto& o : c.contacts) {
        if (o.finger == k.finger) continue;
        others += o.p_OC_O;
        ++count;
      }
      if (count == 0) { all = false; break; }
      const Vector3d to_others = others / count - k.p_OC_O;
      all = all && to_others.norm() > 0 && k.nhat_C_O.dot(to_others.normalized()) >= std::cos(kSqueezeAngle);
    }
    squeezed = all;
  }
  const double narrowest = (extent.max_P - extent.min_P).minCoeff();
  result.gripper_too_small =
      n > 0 && counts.feasible == 0 && narrowest > problem.gripper->profile.max_opening && !squeezed;
  (void)contact_misses;
  if (!cache.arm) result.notes.push_back("reachability skipped: the scene gives no arm");
  if (result.gripper_too_small) {
    result.notes.push_back("gripper too small: the target is wider than the full opening along every principal axis and no grasp is feasible (" +
                           std::to_string(problem.gripper->profile.max_opening * 1000) + " mm)");
  }

  // Ranking: feasible by score, then geometrically valid by score, then the rest; ties by id.
  auto tier = [](const GraspCandidate& c) { return c.filters.feasible() ? 0 : c.filters.geometric_ok() ? 1 : 2; };
  std::stable_sort(result.candidates.begin(), result.candidates.end(), [&](const GraspCandidate& a, const GraspCandidate& b) {
    const int ta = tier(a), tb = tier(b);
    if (ta != tb) return ta < tb;
    if (ta < 2 && a.score != b.score) return a.score > b.score;
    return a.id < b.id;
  });
  RemoveDuplicateGrasps(params.duplicate_distance, params.duplicate_angle, &result.candidates, &counts);
  int rank = 0;
  for (auto& c : result.candidates) c.rank = c.filters.feasible() ? rank++ : -1;

  result.params = {
      {"candidates", params.candidates},
      {"seed", params.seed},
      {"mu", quality.mu},
      {"edges", quality.edges},
      {"contact_model", ContactModelName(quality.model)},
      {"torsional_coefficient", quality.torsional_coefficient},
      {"rho", quality.rho},
      {"com", {quality.p_OScm_O.x(), quality.p_OScm_O.y(), quality.p_OScm_O.z()}},
      {"position_sigma", params.position_sigma},
      {"position_sigma_rel", params.position_sigma_rel},
      {"max_stop_short", params.max_stop_short},
      {"collision_margin", params.collision_margin},
      {"duplicate_distance", params.duplicate_distance},
      {"duplicate_angle", params.duplicate_angle},
      {"approach_clearance", params.approach_clearance},
      {"ranking_metric", MetricName(params.ranking_metric)},
      {"compute_volume", params.compute_volume},
      {"threads", params.threads},
      {"pregrasp_distance", problem.gripper->profile.pregrasp_distance},
      {"sampling",
       {{"tilt_probability", sampling.tilt_probability},
        {"max_tilt", sampling.max_tilt},
        {"square_probability", sampling.square_probability},
        {"centre_probability", sampling.centre_probability},
        {"extent_fraction", sampling.extent_fraction},
        {"closing_offset_share", sampling.closing_offset_share}}},
      {"reachability", cache.arm ? "ik" : "skipped (no arm)"},
  };
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

std::vector<GraspCandidate> ScoreGraspsAtPoses(const PlanningProblem& problem, const std::vector<Isometry3d>& X_OG,
                                               const PlanParams& params) {
  const CollisionCache& cache = Cache(problem);
  const QualityParams quality = ResolvedQuality(problem, params);
  std::vector<GraspCandidate> out(X_OG.size());
  std::atomic<size_t> next{0};
  auto worker = [&]() {
    for (size_t i = next++; i < X_OG.size(); i = next++) {
      Evaluation ev;
      ev.candidate.id = static_cast<int>(i);
      ev.candidate.X_OG = X_OG[i];
      ev.candidate.q_open = cache.q_open;
      ev.candidate.q_grasp = cache.q_open;
      EvaluateAtPose(problem, cache.object_O, params, quality, problem.object_O, &ev);
      GraspCandidate& c = ev.candidate;
      if (c.filters.contacts == Verdict::kPass && c.filters.force_closure == Verdict::kNotEvaluated) {
        // Collision or reachability rejected the pose first: its metrics still come from its contacts.
        auto q = EvaluateGraspQuality(c.contacts, quality, &problem.object_O);
        if (q) {
          c.quality = *q;
          c.score = RankingScore(c.quality, params.ranking_metric);
        }
      }
      out[i] = std::move(ev.candidate);
    }
  };
  const int threads = std::max(1, std::min<int>(params.threads, std::max<int>(1, static_cast<int>(X_OG.size()))));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  return out;
}

}  // namespace graspcheck
