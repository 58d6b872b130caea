// ValidateOptions::after_trial_batch: snapshots drawn for a batch of trials in a row must see
// every trial once, with its own states, and leave the records as they are without batching.
#include <gtest/gtest.h>

#include <map>
#include <mutex>

#include "validation/validate_run.h"
#include "validation/verdict_set.h"

namespace graspcheck {
namespace {

TEST(ValidateBatch, EveryTrialOnceAndTheSameRecords) {
  auto c = BundledVerdictCase(GRASPCHECK_SOURCE_DIR, "parallel_jaw", "box", 7);
  ASSERT_TRUE(c.ok()) << c.error().ToString();
  ASSERT_GE(c->job.grasps.size(), 5u);
  std::map<int, std::vector<std::string>> seen[2];
  std::vector<TrialRecord> records[2];
  std::mutex mutex;  // after_trial runs on the workers
  const int batches[2] = {1, 3};
  for (int run = 0; run < 2; ++run) {
    ValidateOptions opt;
    opt.jobs = 2;
    opt.after_trial_batch = batches[run];
    opt.after_trial = [&, run](TrialRecord* rec, const std::vector<SimState>& states) {
      std::vector<std::string> labels;
      for (const SimState& s : states) labels.push_back(s.label + ":" + s.outcome);
      std::lock_guard<std::mutex> lock(mutex);
      EXPECT_FALSE(seen[run].count(rec->grasp_id)) << "grasp " << rec->grasp_id << " twice";
      seen[run][rec->grasp_id] = labels;
      rec->snapshots = {"batch-" + std::to_string(rec->grasp_id)};
    };
    auto sum = RunValidation(c->job, opt);
    ASSERT_TRUE(sum.ok()) << sum.error().ToString();
    records[run] = sum->records;
  }
  ASSERT_EQ(records[0].size(), c->job.grasps.size());
  ASSERT_EQ(records[1].size(), records[0].size());
  EXPECT_EQ(seen[1], seen[0]);
  EXPECT_EQ(seen[1].size(), records[1].size());
  for (size_t i = 0; i < records[0].size(); ++i) {
    TrialRecord a = records[0][i], b = records[1][i];
    EXPECT_EQ(b.snapshots, std::vector<std::string>{"batch-" + std::to_string(b.grasp_id)});
    EXPECT_FALSE(seen[1][b.grasp_id].empty());
    a.wall_time = b.wall_time = 0;
    EXPECT_EQ(ToJson(a).dump(), ToJson(b).dump()) << "grasp " << a.grasp_id;
  }
}

}  // namespace
}  // namespace graspcheck

namespace graspcheck {
namespace {

// Trials are named by grasp id (resume and the journal match them by it): a job that names two
// grasps alike is refused before any trial runs.
TEST(ValidateBatch, DuplicateGraspIdsAreRefused) {
  auto c = BundledVerdictCase(GRASPCHECK_SOURCE_DIR, "parallel_jaw", "box", 3);
  ASSERT_TRUE(c.ok()) << c.error().ToString();
  ASSERT_GE(c->job.grasps.size(), 2u);
  ValidationJob job = c->job;
  job.grasps[1].id = job.grasps[0].id;
  auto sum = RunValidation(job, ValidateOptions{});
  ASSERT_FALSE(sum.ok());
  EXPECT_EQ(sum.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(sum.error().message.find("appears twice"), std::string::npos) << sum.error().message;
}

}  // namespace
}  // namespace graspcheck
