// The field's grasp files (validation/dataset_*.cpp): each format written in its own layout by the
// test, read back (poses to 1e-12, labels equal); the frame registry against the corpus Franka
// hand; imported grasps scored by closing give the planned metrics (plan, export, re-import).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include <unistd.h>

#include "planner/file_io.h"
#include "planner/grasp_io.h"
#include "planner/plan.h"
#include "planner/scene_io.h"
#include "tests/validation/dataset_files.h"
#include "validation/dataset_export.h"
#include "validation/dataset_grasps.h"
#include "validation/grasp_frames.h"
#include "validation/npy_io.h"
#include "validation/preset_agreement.h"
#include "validation/trial_verdict.h"
#include "validation/validate_run.h"

namespace graspcheck {
namespace {

namespace fs = std::filesystem;
using testing::IsaacGraspYaml;
using testing::GraspNetGroup;
using testing::MultiGripperGraspJson;
using testing::Num;
using testing::PosesCsv;
using testing::WriteText;

constexpr double kPoseTolerance = 1e-12;  // m and rotation entries: the round-trip bound
const std::string kBox = std::string(GRASPCHECK_SOURCE_DIR) + "/assets/objects/box.obj";
const std::string kCorpus = std::string(GRASPCHECK_SOURCE_DIR) + "/../shared/corpus";

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("graspcheck_dataset_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}


// Seeded random palm poses: positions within 10 cm, uniform rotations.
std::vector<Eigen::Isometry3d> RandomPoses(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  std::vector<Eigen::Isometry3d> out;
  for (int k = 0; k < n; ++k) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
    X.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));
    out.push_back(X);
  }
  return out;
}

void ExpectPoseNear(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, const std::string& what) {
  EXPECT_LE((a.matrix() - b.matrix()).cwiseAbs().maxCoeff(), kPoseTolerance) << what;
}


TEST(Npy, RoundTripsShapesAndValuesBitForBit) {
  const fs::path d = TempDir("npy");
  NpyArray a;
  a.shape = {3, 4, 4};
  for (int i = 0; i < 48; ++i) a.data.push_back(std::sin(i) * 1e-3 + i);
  ASSERT_TRUE(WriteNpy((d / "a.npy").string(), a).ok());
  auto b = ReadNpy((d / "a.npy").string());
  ASSERT_TRUE(b.ok()) << b.error().ToString();
  EXPECT_EQ(b->shape, a.shape);
  EXPECT_EQ(b->data, a.data);
  NpyArray v;
  v.shape = {5};
  v.data = {1, 2, 3, 4, 5};
  NpyArray s;
  s.data = {42};
  ASSERT_TRUE(WriteNpz((d / "z.npz").string(), {{"v", v}, {"a", a}, {"s", s}}).ok());
  auto z = ReadNpz((d / "z.npz").string());
  ASSERT_TRUE(z.ok()) << z.error().ToString();
  ASSERT_EQ(z->size(), 3u);
  EXPECT_EQ(z->at("v").shape, v.shape);
  EXPECT_EQ(z->at("v").data, v.data);
  EXPECT_EQ(z->at("a").data, a.data);
  EXPECT_TRUE(z->at("s").shape.empty());
  EXPECT_EQ(z->at("s").data, s.data);
}

// Headers as NumPy writes them for other dtypes and Fortran order.
TEST(Npy, ReadsFloat32IntegersBigEndianAndFortranOrder) {
  auto doc = [](const std::string& header, const std::string& data) {
    std::string h = header;
    while ((10 + h.size() + 1) % 64) h += ' ';
    h += '\n';
    std::string out = "\x93NUMPY";
    out += '\x01';
    out += '\x00';
    out += static_cast<char>(h.size() & 0xff);
    out += static_cast<char>(h.size() >> 8);
    return out + h + data;
  };
  const float f[2] = {1.5f, -2.25f};
  auto a = ParseNpy(doc("{'descr': '<f4', 'fortran_order': False, 'shape': (2,), }", std::string(reinterpret_cast<const char*>(f), 8)), "f4");
  ASSERT_TRUE(a.ok()) << a.error().ToString();
  EXPECT_EQ(a->data, (std::vector<double>{1.5, -2.25}));
  const std::string be("\x3f\xf0\x00\x00\x00\x00\x00\x00", 8);  // 1.0 as big-endian float64
  auto b = ParseNpy(doc("{'descr': '>f8', 'fortran_order': False, 'shape': (1,), }", be), ">f8");
  ASSERT_TRUE(b.ok()) << b.error().ToString();
  EXPECT_EQ(b->data, std::vector<double>{1.0});
  const int32_t m[6] = {1, 4, 2, 5, 3, -6};  // [[1, 2, 3], [4, 5, -6]] in Fortran order
  auto c = ParseNpy(doc("{'descr': '<i4', 'fortran_order': True, 'shape': (2, 3), }", std::string(reinterpret_cast<const char*>(m), 24)), "i4");
  ASSERT_TRUE(c.ok()) << c.error().ToString();
  EXPECT_EQ(c->data, (std::vector<double>{1, 2, 3, 4, 5, -6}));
  EXPECT_FALSE(ParseNpy(doc("{'descr': '<f8', 'fortran_order': False, 'shape': (3,), }", std::string(16, '\0')), "short").ok());
  EXPECT_FALSE(ParseNpy("not numpy", "junk").ok());
}

TEST(GraspFrames, AcronymIsRz90OnTheFrankaHandAndTheFingertipsMatchAcronymsGripper) {
  if (!fs::exists(kCorpus + "/grippers/franka_hand")) GTEST_SKIP() << "../shared/corpus absent: no Franka hand to check against";
  auto model = LoadGripper("franka_hand");
  ASSERT_TRUE(model.ok()) << model.error().ToString();
  auto X_GA = DatasetFrameInPalm("acronym", *model);
  ASSERT_TRUE(X_GA.ok());
  // X_OG = X_OA * Rz(+90 deg): X_GA = Rz(-90 deg), exactly, same origin.
  Eigen::Matrix3d Rz_minus90;
  Rz_minus90 << 0, 1, 0, -1, 0, 0, 0, 0, 1;
  EXPECT_EQ(X_GA->linear(), Rz_minus90);
  EXPECT_EQ(X_GA->translation(), Eigen::Vector3d::Zero());
  // ACRONYM's Franka gripper has its fingertips 0.112 m along z from the frame's origin; the
  // corpus hand (franka_ros hand.urdf) must reach as far from its palm, or the origins differ.
  constexpr double kTipTolerance = 2e-3;  // m: ACRONYM gives the tips to 1 mm
  EXPECT_NEAR(FingertipDepth(*model), 0.112, kTipTolerance);
  // The fingers open along ACRONYM's x (control points at x = +-0.041): the closing axis maps to x.
  EXPECT_NEAR(std::abs((X_GA->inverse().linear() * model->profile.closing_G).x()), 1.0, 1e-15);
}

TEST(GraspFrames, UnknownFrameIsANamedError) {
  auto model = LoadGripper("parallel_jaw");
  ASSERT_TRUE(model.ok());
  auto X = DatasetFrameInPalm("nonsense", *model);
  ASSERT_FALSE(X.ok());
  EXPECT_EQ(X.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(X.error().message.find("acronym"), std::string::npos);
  EXPECT_TRUE(DatasetFrameInPalm("palm", *model)->isApprox(Eigen::Isometry3d::Identity(), 0));
}

TEST(DatasetGrasps, AcronymHdf5RoundTripsPosesLabelsAndObject) {
  const fs::path d = TempDir("acronym");
  auto model = LoadGripper("parallel_jaw");
  ASSERT_TRUE(model.ok());
  GraspExport e;
  e.X_OG = RandomPoses(7, 1);
  e.held = {1, 0, 1, 1, 0, std::nan(""), 1};
  e.epsilon = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7};
  for (int k = 0; k < 7; ++k) e.ids.push_back(10 + k);
  e.object.mesh_path = "meshes/box.obj";
  e.object.scale = 0.5;
  e.object.mass = 0.3;
  e.object.friction = 0.8;
  e.gripper = "parallel_jaw";
  const std::string path = (d / "g.h5").string();
  ASSERT_TRUE(WriteAcronymGrasps(path, e, *model).ok());
  EXPECT_EQ(DetectDatasetFormat(path), "acronym");
  auto r = ReadDatasetGrasps(path);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_EQ(r->format, "acronym");
  EXPECT_EQ(r->frame, "acronym");
  EXPECT_EQ(r->gripper, "parallel_jaw");
  EXPECT_EQ(r->label_name, "object_in_gripper");
  ASSERT_EQ(r->label.size(), 7u);
  for (int k = 0; k < 7; ++k) {
    if (std::isnan(e.held[k])) EXPECT_TRUE(std::isnan(r->label[k]));
    else EXPECT_EQ(r->label[k], e.held[k]);
  }
  EXPECT_EQ(r->object.mesh_path, "meshes/box.obj");
  EXPECT_EQ(r->object.scale, 0.5);
  EXPECT_EQ(r->object.mass, 0.3);
  EXPECT_EQ(r->object.friction, 0.8);
  EXPECT_FALSE(r->object.density.has_value());
  auto c = ImportedCandidates(*r, *model);
  ASSERT_TRUE(c.ok());
  ASSERT_EQ(c->size(), 7u);
  for (int k = 0; k < 7; ++k) ExpectPoseNear((*c)[k].X_OG, e.X_OG[k], "acronym grasp " + std::to_string(k));
  // The transforms on disk are in ACRONYM's frame, not the palm's.
  auto X_GA = DatasetFrameInPalm("acronym", *model);
  ExpectPoseNear(r->X_OA[3], e.X_OG[3] * *X_GA, "X_OA on disk");
  EXPECT_FALSE(ReadDatasetGrasps((d / "missing.h5").string()).ok());
  WriteText(d / "junk.h5", "not hdf5");
  auto junk = ReadDatasetGrasps((d / "junk.h5").string());
  ASSERT_FALSE(junk.ok());
  EXPECT_EQ(junk.error().code, ErrorCode::kUnreadableFormat);
}

TEST(DatasetGrasps, IsaacGraspYamlRoundTripsPosesAndConfidence) {
  const fs::path d = TempDir("isaac");
  const auto X = RandomPoses(4, 2);
  const std::vector<double> conf = {1.0, 0.0, 0.5, 0.25};
  WriteText(d / "g.yaml", IsaacGraspYaml(X, conf, "box.obj", 0.001));
  auto r = ReadDatasetGrasps((d / "g.yaml").string());
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_EQ(r->format, "isaac_grasp");
  EXPECT_EQ(r->frame, "palm");
  EXPECT_EQ(r->object.scale, 0.001);
  EXPECT_EQ(r->object.mesh_path, "box.obj");
  ASSERT_EQ(r->X_OA.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    ExpectPoseNear(r->X_OA[k], X[k], "isaac grasp " + std::to_string(k));
    EXPECT_EQ(r->label[k], conf[k]);
    EXPECT_EQ(r->names[k], "grasp_" + std::to_string(k));
  }
  WriteText(d / "bad.yaml", "format: isaac_grasp\ngrasps:\n  g:\n    position: [0, 0]\n    orientation: {w: 1, xyz: [0, 0, 0]}\n");
  auto bad = ReadDatasetGrasps((d / "bad.yaml").string());
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("grasps.g.position"), std::string::npos) << bad.error().message;
}

TEST(DatasetGrasps, GraspNetGroupNpyAndNpzRoundTrip) {
  const fs::path d = TempDir("graspnet");
  const auto X = RandomPoses(5, 3);
  std::vector<double> score, width, depth;
  for (int k = 0; k < 5; ++k) {
    score.push_back(0.1 * (k + 1));
    width.push_back(0.02 + 0.01 * k);
    depth.push_back(0.01 * (k % 4 + 1));
  }
  const NpyArray a = GraspNetGroup(X, score, width, depth);
  ASSERT_TRUE(WriteNpy((d / "g.npy").string(), a).ok());
  ASSERT_TRUE(WriteNpz((d / "g.npz").string(), {{"grasp_group", a}}).ok());
  for (const char* file : {"g.npy", "g.npz"}) {
    const std::string path = (d / file).string();
    EXPECT_EQ(DetectDatasetFormat(path), "graspnet") << file;
    auto r = ReadDatasetGrasps(path);
    ASSERT_TRUE(r.ok()) << r.error().ToString();
    EXPECT_EQ(r->frame, "graspnet");
    ASSERT_EQ(r->X_OA.size(), 5u);
    for (int k = 0; k < 5; ++k) {
      const double* row = a.data.data() + 17 * k;
      // The file's translation is depth behind X_OA's origin (GraspGroup's centre): the reader
      // moves it forward to the fingertips.
      EXPECT_LE((Eigen::Vector3d(row[13], row[14], row[15]) + row[3] * X[k].linear().col(0) - X[k].translation()).norm(),
                kPoseTolerance);
      ExpectPoseNear(r->X_OA[k], X[k], std::string(file) + " grasp " + std::to_string(k));
      EXPECT_EQ(r->label[k], row[0]);
      EXPECT_EQ(r->width[k], row[1]);
    }
  }
  // The graspnet frame on a gripper: the approach (GraspGroup's x) becomes the palm's approach.
  auto model = LoadGripper("parallel_jaw");
  ASSERT_TRUE(model.ok());
  auto r = ReadDatasetGrasps((d / "g.npy").string());
  auto c = ImportedCandidates(*r, *model);
  ASSERT_TRUE(c.ok());
  const Eigen::Vector3d a_O = (*c)[0].X_OG.linear() * model->profile.approach_G;
  EXPECT_LE((a_O - X[0].linear().col(0)).norm(), kPoseTolerance);
}

TEST(DatasetGrasps, PosesNpyAndCsvRoundTrip) {
  const fs::path d = TempDir("poses");
  GraspExport e;
  e.X_OG = RandomPoses(6, 4);
  ASSERT_TRUE(WritePoseNpy((d / "p.npy").string(), e).ok());
  auto r = ReadDatasetGrasps((d / "p.npy").string());
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_EQ(r->format, "poses");
  ASSERT_EQ(r->X_OA.size(), 6u);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(r->X_OA[k].matrix(), e.X_OG[k].matrix()) << "npy pose " << k << " bit for bit";
  std::vector<double> labels;
  for (int k = 0; k < 6; ++k) labels.push_back(k == 2 ? std::nan("") : k % 2);
  WriteText(d / "p.csv", PosesCsv(e.X_OG, labels));
  EXPECT_EQ(DetectDatasetFormat((d / "p.csv").string()), "poses");
  auto c = ReadDatasetGrasps((d / "p.csv").string());
  ASSERT_TRUE(c.ok()) << c.error().ToString();
  ASSERT_EQ(c->X_OA.size(), 6u);
  for (int k = 0; k < 6; ++k) {
    ExpectPoseNear(c->X_OA[k], e.X_OG[k], "csv pose " + std::to_string(k));
    if (k == 2) EXPECT_TRUE(std::isnan(c->label[k]));
    else EXPECT_EQ(c->label[k], k % 2);
  }
  // graspcheck's own x,y,z,qw.. CSV is not a dataset file: validate reads it as before.
  WriteText(d / "own.csv", "x,y,z,qw,qx,qy,qz\n0,0,0.1,1,0,0,0\n");
  EXPECT_EQ(DetectDatasetFormat((d / "own.csv").string()), "");
}

TEST(DatasetGrasps, MultiGripperGraspJsonRoundTripsResultAndFallTime) {
  const fs::path d = TempDir("mgg");
  const auto X = RandomPoses(3, 5);
  nlohmann::json j = MultiGripperGraspJson("franka_panda", X, {1, 0, 1}, {3.0, 0.42, 3.0});
  WriteText(d / "g.json", j.dump());
  EXPECT_EQ(DetectDatasetFormat((d / "g.json").string()), "multigrippergrasp");
  auto r = ReadDatasetGrasps((d / "g.json").string());
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_EQ(r->gripper, "franka_panda");
  EXPECT_EQ(r->object.name, "box");
  EXPECT_EQ(r->label, (std::vector<double>{1, 0, 1}));
  EXPECT_EQ(r->graded_name, "result_time");
  EXPECT_EQ(r->graded, (std::vector<double>{3.0, 0.42, 3.0}));
  for (int k = 0; k < 3; ++k) ExpectPoseNear(r->X_OA[k], X[k], "mgg pose " + std::to_string(k));
  const auto label = DatasetLabelJson(*r, 1);
  EXPECT_EQ(label["label"], 0.0);
  EXPECT_EQ(label["graded"], 0.42);
  EXPECT_EQ(label["format"], "multigrippergrasp");
  j["result"] = {1, 0};
  WriteText(d / "bad.json", j.dump());
  EXPECT_FALSE(ReadDatasetGrasps((d / "bad.json").string()).ok());
}

// Item 2: a plan exported in each format and imported again is scored by closing at the imported
// poses to exactly the planned metrics.
TEST(ImportedGrasps, PlanExportReimportGivesThePlannedMetrics) {
  const fs::path d = TempDir("reimport");
  Scene scene = SceneFromMesh(kBox);
  scene.gripper = "parallel_jaw";
  auto problem = MakePlanningProblem(scene, LoadOptions{});
  ASSERT_TRUE(problem.ok()) << problem.error().ToString();
  PlanParams pp;
  pp.candidates = 40;
  const PlanResult plan = PlanGrasps(*problem, PlanTarget{&problem->object_O, problem->object_mass, -1}, pp);
  const std::string grasps = (d / "grasps.json").string();
  ASSERT_TRUE(WriteGraspFile(MakeGraspFile(*problem, plan, "parallel_jaw", ""), grasps).ok());
  auto e = MakeGraspExport(grasps, "");
  ASSERT_TRUE(e.ok()) << e.error().ToString();
  std::vector<const GraspCandidate*> planned;
  for (const auto& c : plan.candidates)
    if (c.filters.geometric_ok()) planned.push_back(&c);
  ASSERT_GE(planned.size(), 5u);
  ASSERT_EQ(e->X_OG.size(), planned.size());
  ASSERT_TRUE(WriteGraspExport(*e, "acronym", (d / "g.h5").string()).ok());
  ASSERT_TRUE(WriteGraspExport(*e, "npy", (d / "g.npy").string()).ok());
  EXPECT_TRUE(fs::exists(d / "g_labels.csv"));
  // grasps.json stores rotations as quaternions, so the exported poses differ from the planner's
  // in their last bits: the planned metrics hold to this, and the poses read back from
  // grasps.json score to the re-imported metrics bit for bit.
  constexpr double kQuaternionEncodingTolerance = 1e-9;  // relative
  auto file_poses = ReadGraspFile(grasps);
  ASSERT_TRUE(file_poses.ok());
  std::vector<Eigen::Isometry3d> X_file;
  for (const auto& c : file_poses->candidates)
    if (c.filters.geometric_ok()) X_file.push_back(c.X_OG);
  const std::vector<GraspCandidate> direct = ScoreGraspsAtPoses(*problem, X_file, PlanParams{});
  auto near = [&](double a, double b) { return std::abs(a - b) <= kQuaternionEncodingTolerance * std::max(1.0, std::abs(a)); };
  for (const char* file : {"g.h5", "g.npy"}) {
    ValidationInputs in;
    in.grasps_path = (d / file).string();
    in.object_path = kBox;
    in.gripper = "parallel_jaw";
    in.collision = "hull";
    auto job = MakeValidationJob(in, SimParams{}, nullptr);
    ASSERT_TRUE(job.ok()) << job.error().ToString();
    ASSERT_EQ(job->grasps.size(), planned.size());
    for (size_t k = 0; k < planned.size(); ++k) {
      const GraspCandidate& a = *planned[k];
      const GraspCandidate& b = job->grasps[k];
      const std::string what = std::string(file) + " grasp " + std::to_string(a.id);
      EXPECT_TRUE(job->unscored_reasons[k].empty()) << what << ": " << job->unscored_reasons[k];
      EXPECT_EQ(b.quality.force_closure, a.quality.force_closure) << what;
      EXPECT_TRUE(near(b.quality.epsilon, a.quality.epsilon)) << what << ": " << b.quality.epsilon - a.quality.epsilon;
      EXPECT_TRUE(near(b.quality.epsilon_inf, a.quality.epsilon_inf)) << what;
      EXPECT_TRUE(near(b.quality.sigma_min, a.quality.sigma_min)) << what;
      EXPECT_TRUE(near(b.quality.facet_centrality, a.quality.facet_centrality)) << what;
      const GraspQuality& q = direct[k].quality;
      EXPECT_EQ(b.quality.epsilon, q.epsilon) << what;
      EXPECT_EQ(b.quality.epsilon_inf, q.epsilon_inf) << what;
      EXPECT_EQ(b.quality.sigma_min, q.sigma_min) << what;
      EXPECT_EQ(b.quality.facet_centrality, q.facet_centrality) << what;
      EXPECT_EQ(b.contacts.size(), a.contacts.size()) << what;
      EXPECT_EQ(b.filters.contacts, Verdict::kPass) << what;
    }
  }
}

TEST(ImportedGrasps, NoContactGivesNullMetricsWithAReasonAndTheLabelIsKept) {
  const fs::path d = TempDir("nocontact");
  // Two palm poses: one pinching the box across its 40 mm side, one 1 m away (closing touches nothing).
  std::string csv;
  for (int i = 0; i < 16; ++i) csv += std::string(i ? "," : "") + "m" + std::to_string(i / 4) + std::to_string(i % 4);
  csv += ",label\n";
  const double far_z = 1.0;
  // Palm above the box top (z = 0.12) pointing down (-z): approach +z_G = -z_O, rotation about x by 180 deg.
  for (double z : {0.17, far_z}) {
    const double m[16] = {1, 0, 0, 0, 0, -1, 0, 0, 0, 0, -1, z, 0, 0, 0, 1};
    for (int i = 0; i < 16; ++i) csv += std::string(i ? "," : "") + Num(m[i]);
    csv += z == far_z ? ",0\n" : ",1\n";
  }
  WriteText(d / "p.csv", csv);
  ValidationInputs in;
  in.grasps_path = (d / "p.csv").string();
  in.object_path = kBox;
  in.gripper = "parallel_jaw";
  in.collision = "hull";
  auto job = MakeValidationJob(in, SimParams{}, nullptr);
  ASSERT_TRUE(job.ok()) << job.error().ToString();
  ASSERT_EQ(job->grasps.size(), 2u);
  EXPECT_TRUE(job->unscored_reasons[0].empty()) << job->unscored_reasons[0];
  EXPECT_EQ(job->grasps[0].filters.contacts, Verdict::kPass) << job->grasps[0].filters.reason;
  EXPECT_NE(job->unscored_reasons[1].find("closing found no contact"), std::string::npos) << job->unscored_reasons[1];
  job->protocols = {"close"};
  auto sum = RunValidation(*job, ValidateOptions{});
  ASSERT_TRUE(sum.ok()) << sum.error().ToString();
  ASSERT_EQ(sum->records.size(), 2u);
  const nlohmann::json far = ToJson(sum->records[1]);
  ASSERT_TRUE(far["metrics"].is_object());
  ASSERT_TRUE(far["metrics"].contains("epsilon"));
  EXPECT_TRUE(far["metrics"]["epsilon"].is_null()) << far["metrics"].dump();
  EXPECT_NE(far.value("metrics_reason", "").find("no contact"), std::string::npos);
  EXPECT_EQ(far["dataset"]["label"], 0.0);
  EXPECT_EQ(far["dataset"]["format"], "poses");
  const nlohmann::json near = ToJson(sum->records[0]);
  EXPECT_TRUE(near["metrics"]["epsilon"].is_number());
  EXPECT_FALSE(near.contains("metrics_reason"));
  EXPECT_EQ(near["dataset"]["label"], 1.0);
  double eps;
  EXPECT_FALSE(TrialMetric(sum->records[1], "epsilon", &eps)) << "a null metric must not read as 0";
}

}  // namespace
}  // namespace graspcheck

namespace graspcheck {
namespace {

// Records with dataset labels against verdicts: the confusion matrix and Cohen's kappa by hand.
TEST(DatasetAgreement, ConfusionMatrixAndKappaOfLabelsAgainstVerdicts) {
  // label success/held: 3 both, 1 label-only, 2 held-only, 4 neither: n = 10,
  // p_o = 0.7, p_label = 0.4, p_held = 0.5, p_e = 0.5, kappa = 0.4.
  std::vector<TrialRecord> trials;
  auto add = [&](double label, bool held, int count) {
    for (int i = 0; i < count; ++i) {
      TrialRecord t;
      t.grasp_id = static_cast<int>(trials.size());
      ProtocolResult close;
      close.protocol = "close";
      close.outcome = held ? Outcome::kHeld : Outcome::kSlipped;
      t.protocols.push_back(close);
      t.held_all = held;
      t.dataset = {{"format", "acronym"}, {"label_name", "object_in_gripper"}, {"label", label}};
      trials.push_back(t);
    }
  };
  add(1, true, 3);
  add(1, false, 1);
  add(0, true, 2);
  add(0.2, false, 4);
  TrialRecord unlabelled;  // no label: not counted
  unlabelled.protocols.push_back(trials[0].protocols[0]);
  trials.push_back(unlabelled);
  const nlohmann::json a = DatasetAgreement(trials, AgreementParams{});
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a["n"], 10);
  EXPECT_EQ(a["label_name"], "object_in_gripper");
  EXPECT_EQ(a["confusion"]["label_success_held"], 3);
  EXPECT_EQ(a["confusion"]["label_success_failed"], 1);
  EXPECT_EQ(a["confusion"]["label_failure_held"], 2);
  EXPECT_EQ(a["confusion"]["label_failure_failed"], 4);
  EXPECT_NEAR(a["raw"]["value"].get<double>(), 0.7, 1e-15);
  EXPECT_NEAR(a["kappa"]["value"].get<double>(), 0.4, 1e-15);
  EXPECT_LE(a["kappa"]["ci95"][0].get<double>(), 0.4);
  EXPECT_GE(a["kappa"]["ci95"][1].get<double>(), 0.4);
  EXPECT_TRUE(DatasetAgreement({unlabelled}, AgreementParams{}).empty());
}

}  // namespace
}  // namespace graspcheck
