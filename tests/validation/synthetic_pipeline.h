// Test-only stand-in stages for the harness tests: deterministic trial records derived from
// the unit seed, so that scheduling, resume, sharding, merge and reporting can be checked
// exactly. The product runs the real stages (MakeDefaultPipeline); these never ship.
#pragma once

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <thread>

#include "planner/file_io.h"
#include "validation/run.h"

namespace graspcheck::testing {

// A valid 1x1 PNG, so that the report has real image files to reference.
inline void WriteTinyPng(const std::string& path) {
  static const unsigned char kPng[] = {
      0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48, 0x44, 0x52, 0x00, 0x00,
      0x00, 0x01, 0x00, 0x00, 0x00, 0x01, 0x08, 0x06, 0x00, 0x00, 0x00, 0x1f, 0x15, 0xc4, 0x89, 0x00, 0x00, 0x00,
      0x0d, 0x49, 0x44, 0x41, 0x54, 0x78, 0x9c, 0x63, 0xd0, 0x58, 0x60, 0xf3, 0x1f, 0x00, 0x03, 0xfc, 0x02, 0x04,
      0x78, 0xb5, 0x01, 0xe0, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  WriteFileAtomic(path, std::string(reinterpret_cast<const char*>(kPng), sizeof kPng));
}

inline double Unit01(std::mt19937_64& rng) { return double(rng() >> 11) / double(1ull << 53); }

struct SyntheticOptions {
  int sleep_ms = 0;                 // per trial, to make kills and parallel speed observable
  std::atomic<int>* simulated = nullptr;  // counts simulate calls
  bool images = false;
  std::atomic<int>* planned = nullptr;    // counts plan calls
  std::atomic<int>* reloaded = nullptr;   // counts plans reloaded by load_plan
  int plan_sleep_ms = 0;            // per plan: a long planning step
};

// The synthetic plan of a unit (what plan computes and load_plan reads back).
inline PlannedUnit SyntheticPlan(const Suite& suite, const SuiteUnit& u) {
  PlannedUnit pu;
  std::mt19937_64 rng(u.seed);
  const int n = 2 + static_cast<int>(rng() % static_cast<uint64_t>(suite.grasps_per_object - 1));
  for (int k = 0; k < n; ++k) pu.grasp_ids.push_back(3 * k + 1);
  pu.info.plan = {{"candidates", suite.candidates}, {"inputs", {{"mesh_hash", HashStringHex(u.object.name)}}}};
  return pu;
}

inline Pipeline SyntheticPipeline(SyntheticOptions opt = {}) {
  Pipeline p;
  p.description = "synthetic (tests only)";
  // The plan leaves a marker, as the real one leaves planned.json; load_plan finds it.
  p.plan = [opt](const Suite& suite, const SuiteUnit& u, const std::string& out, const std::string& unit_dir,
                 PlanProgress* progress) -> Expected<PlannedUnit> {
    if (opt.planned) ++*opt.planned;
    if (opt.plan_sleep_ms) {  // screens suite.candidates frames over plan_sleep_ms
      progress->generated += suite.candidates;
      for (int c = 0; c < suite.candidates; ++c) {
        std::this_thread::sleep_for(std::chrono::microseconds(1000 * opt.plan_sleep_ms / std::max(1, suite.candidates)));
        ++progress->screened;
      }
    }
    if (u.object.name == "bad_mesh") return MakeError(ErrorCode::kEmptyMesh, "synthetic: no triangles");
    if (u.object.name == "throws") throw std::runtime_error("synthetic: a broken invariant");
    if (u.object.name == "ungraspable") return PlannedUnit{};  // planned, nothing passed the filters
    std::filesystem::create_directories(std::filesystem::path(out) / unit_dir);
    WriteFileAtomic((std::filesystem::path(out) / unit_dir / "planned.txt").string(), u.key);
    return SyntheticPlan(suite, u);
  };
  p.load_plan = [opt](const Suite& suite, const SuiteUnit& u, const std::string& out,
                      const std::string& unit_dir) -> Expected<PlannedUnit> {
    auto marker = ReadFile((std::filesystem::path(out) / unit_dir / "planned.txt").string());
    if (!marker || *marker != u.key) return MakeError(ErrorCode::kFileNotFound, "not planned before");
    if (opt.reloaded) ++*opt.reloaded;
    return SyntheticPlan(suite, u);
  };
  p.simulate = [opt](const Suite& suite, const SuiteUnit& u, const PlannedUnit&, int gid, const std::string& out,
                     const std::string& unit_dir) {
    if (opt.simulated) ++*opt.simulated;
    if (opt.sleep_ms) std::this_thread::sleep_for(std::chrono::milliseconds(opt.sleep_ms));
    std::mt19937_64 rng(u.seed ^ (0x9e3779b97f4a7c15ull * static_cast<uint64_t>(gid + 1)));
    TrialRecord t;
    t.X_OG = std::array<double, 7>{0.001 * gid, 0.0, 0.1, 1.0, 0.0, 0.0, 0.0};  // as RecordPrediction writes it
    const double quality = Unit01(rng);
    t.predicted_force_closure = quality > 0.3;
    t.epsilon = t.predicted_force_closure ? 0.2 * quality : 0.0;
    t.metrics = {{"epsilon", t.epsilon}, {"epsilon_inf", t.epsilon * 1.7 + 0.01 * Unit01(rng)},
                 {"volume", 1e-4 * quality * quality}, {"sigma_min", Unit01(rng)}, {"facet_centrality", Unit01(rng)}};
    const bool held = quality + 0.3 * (Unit01(rng) - 0.5) > 0.5;
    for (const auto& name : suite.protocols) {
      ProtocolResult r;
      r.protocol = name;
      r.outcome = held ? Outcome::kHeld : (name == "close" ? Outcome::kHeld : Outcome::kSlipped);
      r.max_translation = held ? 0.001 * Unit01(rng) : 0.02;
      r.sim_time = 1.0;
      r.steps = 240;
      if (name == "wrench") {
        r.breaking_wrench = {10 * quality, 12 * quality};
        t.empirical_epsilon = 10 * quality / 70.0;
      }
      t.protocols.push_back(r);
    }
    if (u.object.name == "blowup" && gid == 4) t.protocols.back().outcome = Outcome::kUnstable;
    t.held_all = held;
    if (opt.images) {
      const std::string rel = unit_dir + "/snap_" + std::to_string(gid) + ".png";
      WriteTinyPng((std::filesystem::path(out) / rel).string());
      t.snapshots.push_back(rel);
    }
    return t;
  };
  p.render = [opt](const Suite&, const SuiteUnit&, const PlannedUnit&, const std::vector<TrialRecord>&,
                   const std::string& out, const std::string& unit_dir, UnitResult* info) {
    if (!opt.images) return;
    info->figures.push_back(unit_dir + "/decomposition.png");
    info->contact_sheet = unit_dir + "/contact_sheet.png";
    WriteTinyPng((std::filesystem::path(out) / info->figures[0]).string());
    WriteTinyPng((std::filesystem::path(out) / info->contact_sheet).string());
  };
  return p;
}

inline Suite SyntheticSuite() {
  Suite s;
  s.name = "synthetic";
  for (const char* n : {"box", "mug", "bad_mesh", "glass", "blowup", "bottle"})
    s.objects.push_back({n, std::string("/nonexistent/") + n + ".obj", "", 1.0, ""});
  s.grippers = {"parallel_jaw", "three_contact"};
  s.grasps_per_object = 9;
  s.protocols = {"close", "gravity6", "shake", "wrench"};
  s.bootstrap_samples = 200;
  return s;
}

inline std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// summary.json without its timing block: what two identical runs must share bit for bit.
inline std::string SummaryWithoutTiming(const std::string& dir) {
  auto j = nlohmann::json::parse(ReadAll(dir + "/summary.json"));
  j.erase("timing");
  return j.dump();
}

// Tears a journal's last line in place, as a kill mid-write does: the last record loses its
// second half and its newline. False when the file holds too little to tear.
inline bool TearLastLine(const std::string& path) {
  std::string text = ReadAll(path);
  if (text.size() <= 2) return false;
  const size_t last_start = text.rfind('\n', text.size() - 2) + 1;
  text.resize(last_start + (text.size() - last_start) / 2);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  return true;
}

inline std::string FreshDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("graspcheck_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir.string();
}

}  // namespace graspcheck::testing
