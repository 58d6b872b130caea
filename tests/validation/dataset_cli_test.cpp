// `graspcheck export` and `graspcheck validate` on a dataset file: plan, export as ACRONYM HDF5
// with the verdicts, validate the export (--jobs 2), and the labels come back beside the verdicts.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "../cli_run.h"
#include "tests/validation/csv_table.h"
#include "validation/dataset_grasps.h"

namespace graspcheck {
namespace {

namespace fs = std::filesystem;
using testing::CliRun;

CliRun Tool(const std::string& args) { return testing::RunGraspcheck(args); }
const std::string kBox = std::string(GRASPCHECK_SOURCE_DIR) + "/assets/objects/box.obj";

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::vector<nlohmann::json> Records(const fs::path& trials) {
  std::vector<nlohmann::json> out;
  std::ifstream in(trials);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) out.push_back(nlohmann::json::parse(line));
  return out;
}

TEST(DatasetCli, ExportedVerdictsComeBackAsTheDatasetsLabels) {
  const fs::path d = fs::temp_directory_path() / ("graspcheck_dataset_cli_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  const std::string dir = d.string();
  ASSERT_EQ(Tool("plan " + kBox + " --gripper parallel_jaw --candidates 40 --seed 2 --out " + dir + "/plan").code, 0);
  CliRun v = Tool("validate " + dir + "/plan/grasps.json --grasps 4 --protocols close,gravity6 --out " + dir + "/v1");
  ASSERT_EQ(v.code, 0) << v.out;
  CliRun e = Tool("export " + dir + "/plan/grasps.json --trials " + dir + "/v1/trials.jsonl --format acronym --out " + dir +
                  "/g.h5");
  ASSERT_EQ(e.code, 0) << e.out;
  auto data = ReadDatasetGrasps(dir + "/g.h5");
  ASSERT_TRUE(data.ok()) << data.error().ToString();
  const auto planned = Records(dir + "/v1/trials.jsonl");
  ASSERT_EQ(planned.size(), 4u);
  // The .h5 names its gripper and object: validate needs neither flag.
  CliRun w = Tool("validate " + dir + "/g.h5 --grasps 4 --protocols close,gravity6 --jobs 2 --out " + dir + "/v2");
  ASSERT_EQ(w.code, 0) << w.out;
  const auto imported = Records(dir + "/v2/trials.jsonl");
  ASSERT_EQ(imported.size(), 4u);
  for (size_t k = 0; k < 4; ++k) {
    const auto& label = imported[k]["dataset"];
    EXPECT_EQ(label["format"], "acronym");
    EXPECT_EQ(label["label_name"], "object_in_gripper");
    if (!label["label"].is_null()) {  // null: the planned trial did not count (unstable)
      EXPECT_EQ(label["label"], planned[k]["held_all"].get<bool>() ? 1.0 : 0.0) << k;
    }
    EXPECT_EQ(imported[k]["gripper"], "parallel_jaw");
    EXPECT_TRUE(imported[k]["metrics"]["epsilon"].is_number());
  }
  // trials.csv: the dataset's label beside held_all, and the imported poses are the planned ones
  // (ACRONYM's frame and back: 1e-12).
  const auto planned_csv = testing::CsvTable(ReadText(d / "v1" / "trials.csv"));
  const auto imported_csv = testing::CsvTable(ReadText(d / "v2" / "trials.csv"));
  ASSERT_EQ(planned_csv.size(), 8u);  // 4 trials x (close, gravity6)
  ASSERT_EQ(imported_csv.size(), 8u);
  for (size_t r = 0; r < 8; ++r) {
    const auto& row = imported_csv[r];
    const auto& label = imported[r / 2]["dataset"];
    EXPECT_EQ(row.at("dataset_format"), "acronym");
    EXPECT_EQ(row.at("dataset_label_name"), "object_in_gripper");
    EXPECT_EQ(row.at("dataset_label"), label["label"].is_null() ? "" : label["label"].get<double>() ? "1" : "0") << r;
    EXPECT_EQ(planned_csv[r].at("dataset_label"), "");
    for (const char* k : {"p_OG_x", "p_OG_y", "p_OG_z"})
      EXPECT_NEAR(std::stod(row.at(k)), std::stod(planned_csv[r].at(k)), 1e-12) << r << " " << k;
    double dot = 0;  // q and -q are one rotation (a half turn's w = +-1e-17 may pick either)
    for (const char* k : {"q_OG_w", "q_OG_x", "q_OG_y", "q_OG_z"}) dot += std::stod(row.at(k)) * std::stod(planned_csv[r].at(k));
    EXPECT_NEAR(std::abs(dot), 1.0, 1e-12) << r;
  }
  // report.html: the dataset labels' section for the imported grasps only.
  EXPECT_NE(ReadText(d / "v2" / "report.html").find("<h2 id=\"dataset\">"), std::string::npos);
  EXPECT_EQ(ReadText(d / "v1" / "report.html").find("<h2 id=\"dataset\">"), std::string::npos);
  CliRun n = Tool("export " + dir + "/plan/grasps.json --format npy --out " + dir + "/g.npy");
  ASSERT_EQ(n.code, 0) << n.out;
  EXPECT_TRUE(fs::exists(d / "g_labels.csv"));
  // render grasp reads a dataset's file as validate does (the .h5 names its object and gripper;
  // the .npy needs --mesh), and a grasp index beyond the file is a usage error.
  CliRun r1 = Tool("render grasp " + dir + "/g.h5 --index 1 --width 160 --height 120 -o " + dir + "/g_h5.png");
  EXPECT_EQ(r1.code, 0) << r1.out;
  EXPECT_TRUE(fs::exists(d / "g_h5.png"));
  CliRun r2 = Tool("render grasp " + dir + "/g.npy --mesh " + kBox + " --width 160 --height 120 -o " + dir + "/g_npy.png");
  EXPECT_EQ(r2.code, 0) << r2.out;
  EXPECT_TRUE(fs::exists(d / "g_npy.png"));
  EXPECT_EQ(Tool("render grasp " + dir + "/g.h5 --index 4000 -o " + dir + "/g_bad.png").code, 2);
  EXPECT_EQ(Tool("export " + dir + "/plan/grasps.json --format xml --out " + dir + "/g.xml").code, 2);
  EXPECT_EQ(Tool("validate " + dir + "/g.npy --format nonsense --object " + kBox + " --out " + dir + "/v3").code, 2);
  EXPECT_EQ(Tool("validate " + dir + "/g.npy --frame nonsense --object " + kBox + " --out " + dir + "/v3").code, 2);
  fs::remove_all(d);
}

}  // namespace
}  // namespace graspcheck
