// trials.csv is tidy (validation/trials_csv.h): one value per cell, empty where missing, the planned
// pose in named columns that give X_OG back, the dataset's label beside the verdict, and
// docs/trials.md documents every column of the one column list with its unit.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "sim/sim_params.h"
#include "sim/trial.h"
#include "tests/validation/csv_table.h"
#include "validation/trial_verdict.h"
#include "validation/trials_csv.h"

namespace graspcheck {
namespace {
namespace fs = std::filesystem;

// Poses go through 17-significant-digit text: they come back to the last bits or within a few ulps.
constexpr double kPoseTolerance = 1e-12;

std::vector<std::map<std::string, std::string>> Table(const std::string& csv) { return testing::CsvTable(csv); }

GraspCandidate Planned(int id, const Eigen::Isometry3d& X_OG) {
  GraspCandidate g;
  g.id = id;
  g.X_OG = X_OG;
  g.quality.force_closure = true;
  g.quality.epsilon = 0.125;
  g.score = 0.125;
  return g;
}

ProtocolResult Protocol(const std::string& name, Outcome o) {
  ProtocolResult p;
  p.protocol = name;
  p.outcome = o;
  p.sim_time = 0.5;
  p.steps = 120;
  p.max_translation = 0.002;
  p.contact_count = {4, 3};
  return p;
}

// A trial that held close, slipped in gravity6 along -y and never ran wrench, from a dataset.
TrialRecord Trial(const Eigen::Isometry3d& X_OG) {
  TrialRecord t;
  t.object = "box";
  t.gripper = "parallel_jaw";
  t.grasp_id = 7;
  RecordPrediction(Planned(7, X_OG), &t);
  ProtocolResult close = Protocol("close", Outcome::kHeld);
  close.closing_translation = 0.001;
  close.closing_rotation = -1;  // close ended before settling: missing
  ProtocolResult g6 = Protocol("gravity6", Outcome::kSlipped);
  g6.time_to_slip = 0.25;
  for (const char* d : kGravity6Directions)
    g6.sub_outcomes.push_back(std::string(d) + ":" + (std::string(d) == "-y" ? "slipped" : "held"));
  ProtocolResult wrench = Protocol("wrench", Outcome::kNotRun);
  wrench.contact_count.clear();
  t.protocols = {close, g6, wrench};
  t.dataset = {{"format", "acronym"}, {"label_name", "object_in_gripper"}, {"label", 1.0}};
  return t;
}

Eigen::Isometry3d SomePose() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(2.5, Eigen::Vector3d(0.3, -0.8, 0.52).normalized()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.0123, -0.0456, 0.0789);
  return X;
}

double Cell(const std::map<std::string, std::string>& row, const std::string& name) {
  EXPECT_TRUE(row.count(name)) << name;
  EXPECT_FALSE(row.at(name).empty()) << name;
  return std::stod(row.at(name));
}

TEST(TrialsCsv, ThePoseColumnsGiveThePlannedPoseBack) {
  const Eigen::Isometry3d X_OG = SomePose();
  const auto rows = Table(TrialsCsv({Trial(X_OG)}, {"epsilon"}));
  ASSERT_EQ(rows.size(), 3u);
  for (const auto& r : rows) {
    const Eigen::Vector3d p(Cell(r, "p_OG_x"), Cell(r, "p_OG_y"), Cell(r, "p_OG_z"));
    const Eigen::Quaterniond q(Cell(r, "q_OG_w"), Cell(r, "q_OG_x"), Cell(r, "q_OG_y"), Cell(r, "q_OG_z"));
    EXPECT_GE(q.w(), 0.0);
    EXPECT_NEAR(q.norm(), 1.0, kPoseTolerance);
    EXPECT_LT((p - X_OG.translation()).norm(), kPoseTolerance);
    EXPECT_LT((q.toRotationMatrix() - X_OG.linear()).norm(), kPoseTolerance);
  }
}

TEST(TrialsCsv, AQuaternionAndItsNegativeAreSpelledOnce) {
  // Half turns have w = 0, where Eigen's matrix-to-quaternion may give either sign and -0.
  const std::vector<Eigen::Vector3d> axes = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),
                                             Eigen::Vector3d(1, -1, 0).normalized(), Eigen::Vector3d(-1, 2, -3).normalized()};
  for (const auto& axis : axes) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(M_PI, axis).toRotationMatrix();
    const auto rows = Table(TrialsCsv({Trial(X)}, {}));
    std::string first_nonzero;
    for (const char* k : {"q_OG_w", "q_OG_x", "q_OG_y", "q_OG_z"}) {
      const std::string v = rows[0].at(k);
      EXPECT_NE(v, "-0") << k;
      if (first_nonzero.empty() && std::stod(v) != 0) first_nonzero = v;
    }
    EXPECT_NE(first_nonzero.substr(0, 1), "-") << axis.transpose();
    const Eigen::Quaterniond q(Cell(rows[0], "q_OG_w"), Cell(rows[0], "q_OG_x"), Cell(rows[0], "q_OG_y"),
                               Cell(rows[0], "q_OG_z"));
    EXPECT_LT((q.toRotationMatrix() - X.linear()).norm(), kPoseTolerance) << axis.transpose();
  }
}

TEST(TrialsCsv, OneValuePerCellAndMissingValuesAreEmpty) {
  TrialRecord error;  // could not run: one row, no protocol, no pose recorded (an old record)
  error.object = "box";
  error.gripper = "parallel_jaw";
  error.grasp_id = 8;
  error.error = "simulation_failed: diverged";
  const auto rows = Table(TrialsCsv({Trial(SomePose()), error}, {"epsilon"}));
  ASSERT_EQ(rows.size(), 4u);
  for (const auto& r : rows)
    for (const auto& [k, v] : r) {
      EXPECT_NE(v, "-1") << k << ": a missing value is empty, never -1";
      EXPECT_EQ(v.find(';'), std::string::npos) << k << " packs a list: " << v;
    }
  const auto& close = rows[0];
  EXPECT_EQ(close.at("protocol"), "close");
  EXPECT_EQ(close.at("component"), "");                 // planned on the whole object
  EXPECT_EQ(close.at("time_to_slip_s"), "");            // never slipped
  EXPECT_EQ(close.at("empirical_epsilon"), "");         // wrench did not run
  EXPECT_EQ(close.at("closing_translation_m"), "0.001");
  EXPECT_EQ(close.at("closing_rotation_rad"), "");      // -1 in the record
  EXPECT_EQ(close.at("final_contacts"), "3");
  EXPECT_EQ(close.at("gravity6_plus_x"), "");           // not a gravity6 row
  const auto& g6 = rows[1];
  EXPECT_EQ(g6.at("time_to_slip_s"), "0.25");
  EXPECT_EQ(g6.at("closing_translation_m"), "");
  for (const char* d : kGravity6Directions)
    EXPECT_EQ(g6.at(Gravity6Column(d)), std::string(d) == "-y" ? "slipped" : "held") << d;
  EXPECT_EQ(Gravity6Column("-y"), "gravity6_minus_y");
  const auto& wrench = rows[2];  // not run: no measurements at all
  EXPECT_EQ(wrench.at("outcome"), "not-run");
  for (const char* k : {"max_translation_m", "max_rotation_rad", "sim_time_s", "steps", "min_breaking_wrench",
                        "final_contacts", "time_to_slip_s"})
    EXPECT_EQ(wrench.at(k), "") << k;
  for (const auto& r : {close, g6, wrench}) {
    EXPECT_EQ(r.at("dataset_format"), "acronym");
    EXPECT_EQ(r.at("dataset_label_name"), "object_in_gripper");
    EXPECT_EQ(r.at("dataset_label"), "1");
    EXPECT_EQ(r.at("epsilon"), "0.125");
  }
  const auto& err = rows[3];
  EXPECT_EQ(err.at("protocol"), "");
  EXPECT_EQ(err.at("outcome"), "");
  EXPECT_EQ(err.at("p_OG_x"), "");
  EXPECT_EQ(err.at("dataset_label"), "");
  EXPECT_EQ(err.at("steps"), "");
  EXPECT_EQ(err.at("error"), "simulation_failed: diverged");
}

TEST(TrialsCsv, TheSameBytesFromRecordsReadBackFromJsonl) {
  // A resumed run writes trials.csv from trials.jsonl: the pose must survive the JSON round trip.
  std::vector<TrialRecord> trials = {Trial(SomePose()), Trial(Eigen::Isometry3d::Identity())};
  std::vector<TrialRecord> back;
  for (const auto& t : trials) back.push_back(TrialRecordFromJson(nlohmann::json::parse(ToJson(t).dump())));
  EXPECT_EQ(TrialsCsv(trials, {"epsilon"}), TrialsCsv(back, {"epsilon"}));
  EXPECT_TRUE(back[0].X_OG.has_value());
  // A record written before the pose was recorded reads without one.
  nlohmann::json old = ToJson(trials[0]);
  old.erase("X_OG");
  EXPECT_FALSE(TrialRecordFromJson(old).X_OG.has_value());
}

// docs/trials.md, "trials.csv": a table | `column` | unit | meaning |, one row per column of
// TrialsCsvColumns ("<metric>" for the metric columns), in the same order, with the same unit.
TEST(TrialsCsv, DocsTrialsMdDocumentsEveryColumnWithItsUnit) {
  std::ifstream in(fs::path(GRASPCHECK_SOURCE_DIR) / "docs" / "trials.md");
  ASSERT_TRUE(in) << "docs/trials.md";
  std::string line;
  bool in_section = false;
  std::vector<std::pair<std::string, std::string>> documented;  // (column, unit)
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) in_section = line == "## trials.csv";
    if (!in_section || line.rfind("| `", 0) != 0) continue;
    std::vector<std::string> cells;
    std::stringstream s(line.substr(1));
    std::string cell;
    while (std::getline(s, cell, '|')) {
      const size_t a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
      cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
    }
    ASSERT_GE(cells.size(), 3u) << line;
    ASSERT_GE(cells[0].size(), 2u) << line;
    documented.emplace_back(cells[0].substr(1, cells[0].size() - 2), cells[1]);
  }
  std::string expected;
  for (const auto& c : TrialsCsvColumns({"<metric>"}))
    expected += "| `" + c.name + "` | " + (c.unit.empty() ? "-" : c.unit) + " | " + c.doc + " |\n";
  std::string got;
  for (const auto& [name, unit] : documented) got += name + " " + unit + "\n";
  std::string want;
  for (const auto& c : TrialsCsvColumns({"<metric>"})) want += c.name + " " + (c.unit.empty() ? "-" : c.unit) + "\n";
  EXPECT_EQ(got, want) << "docs/trials.md's trials.csv table must list every column with its unit, in order:\n"
                       << expected;
}

}  // namespace
}  // namespace graspcheck
