// Progress as a terminal shows it: time-based updates during a long planning step, what each
// stage does, an ETA from measured costs, and lines that never wrap.
#include "validation/progress.h"

#include <mutex>

#include <gtest/gtest.h>

#include "tests/validation/synthetic_pipeline.h"

namespace graspcheck {
namespace {
using namespace graspcheck::testing;

ProgressState Busy() {
  ProgressState s;
  s.units_done = 3;
  s.units_total = 20;
  s.trials_done = 120;
  s.trials_total = 290;
  s.trials_estimated = true;
  s.elapsed_seconds = 24;
  s.object = "a_long_object_name_from_a_scanned_dataset_\xC3\xA9";  // not ASCII at its end
  s.gripper = "robotiq_2f85";
  s.stage = "planning";
  s.units_planning = 1;
  s.candidates_screened = 120;
  s.candidates_total = 400;
  s.eta_seconds = 33;
  return s;
}

TEST(ProgressBar, NeverReachesTheLastColumnAndIsAscii) {
  for (int width = 20; width <= 240; ++width) {
    const std::string bar = FormatProgressBar(Busy(), width);
    EXPECT_LE(static_cast<int>(bar.size()), width - 1) << width;
    for (unsigned char c : bar) EXPECT_TRUE(c >= 32 && c < 127) << width;
  }
  // With room, it says what runs now.
  const std::string wide = FormatProgressBar(Busy(), 200);
  EXPECT_NE(wide.find("x robotiq_2f85 planning 120/400"), std::string::npos) << wide;
  EXPECT_NE(wide.find("ETA 0:33"), std::string::npos) << wide;
}

TEST(ProgressLine, NamesTheObjectGripperStageAndCandidates) {
  const std::string line = FormatProgressLine(Busy());
  EXPECT_NE(line.find("objects 3/20"), std::string::npos) << line;
  EXPECT_NE(line.find("trials 120/~290"), std::string::npos) << line;
  EXPECT_NE(line.find("x robotiq_2f85 planning (120/400 candidates screened)"), std::string::npos) << line;
  EXPECT_NE(line.find("ETA 0:33"), std::string::npos) << line;
}

TEST(ProgressEta, FromMeasuredCostsOverTheWorkers) {
  // 4 units to plan at 10 s and 100 trials at 0.5 s, on 2 workers: (40 + 50) / 2.
  EXPECT_DOUBLE_EQ(EstimateSecondsLeft(4, 10.0, 100, 0.5, 2), 45.0);
  EXPECT_LT(EstimateSecondsLeft(4, -1, 100, 0.5, 2), 0) << "no plan measured yet: unknown";
  EXPECT_LT(EstimateSecondsLeft(0, -1, 100, -1, 2), 0) << "no trial measured yet: unknown";
  EXPECT_DOUBLE_EQ(EstimateSecondsLeft(0, -1, 0, -1, 1), 0.0) << "nothing left";
  ProgressState s = Busy();
  EXPECT_DOUBLE_EQ(ProgressEta(s), 33.0);
  s.eta_seconds = -1;  // unmeasured: the trial rate (5 trials/s, 170 left)
  EXPECT_DOUBLE_EQ(ProgressEta(s), 34.0);
}

TEST(RunProgress, TimeBasedDuringALongPlanningStep) {
  const std::string dir = FreshDir("progress_time");
  Suite suite = SyntheticSuite();
  suite.objects.resize(1);
  suite.grippers.resize(1);
  SyntheticOptions opt;
  opt.plan_sleep_ms = 1500;  // one planning step longer than several periods
  std::mutex m;
  std::vector<ProgressState> seen;
  RunOptions o;
  o.out_dir = dir;
  o.progress_period = 0.1;
  o.progress = [&](const ProgressState& s) {
    std::lock_guard<std::mutex> lock(m);
    seen.push_back(s);
  };
  auto r = RunSuite(suite, SyntheticPipeline(opt), o);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  int while_planning = 0;
  long last_screened = 0;
  for (const auto& s : seen)
    if (s.stage == std::string("planning") && s.units_planning == 1) {
      ++while_planning;
      EXPECT_EQ(s.object, "box");
      EXPECT_EQ(s.gripper, "parallel_jaw");
      EXPECT_LT(s.eta_seconds, 0) << "nothing measured while the first plan runs";
      // The planner's own count of candidates screened, rising while it works.
      EXPECT_EQ(s.candidates_total, suite.candidates);
      EXPECT_GE(s.candidates_screened, last_screened);
      last_screened = s.candidates_screened;
    }
  EXPECT_GT(last_screened, 0);
  // 1.5 s of planning at 0.1 s: about 15 reports; a loaded machine may lose a few.
  EXPECT_GE(while_planning, 5);
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back().units_done, seen.back().units_total) << "the last report is the finished run";
  EXPECT_EQ(seen.back().trials_done, static_cast<int>(r->trials.size()));
  EXPECT_DOUBLE_EQ(seen.back().eta_seconds, 0.0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace graspcheck
