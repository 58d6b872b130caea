// The harness machinery on deterministic stand-in stages: results folder, failing objects,
// thread-count independence, resume after a real SIGKILL, shards + merge = unsharded.
#include "validation/run.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <set>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "tests/validation/synthetic_pipeline.h"
#include "validation/merge.h"
#include "validation/results_folder.h"
#include "validation/trials_jsonl.h"

namespace graspcheck {
namespace {
namespace fs = std::filesystem;
using namespace graspcheck::testing;

RunResults MustRun(const Suite& suite, const Pipeline& p, const std::string& dir, int jobs = 1, Shard shard = {}) {
  RunOptions o;
  o.out_dir = dir;
  o.jobs = jobs;
  o.shard = shard;
  auto r = RunSuite(suite, p, o);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().ToString());
  return r.ok() ? *r : RunResults{};
}

int CountLines(const std::string& text) { return static_cast<int>(std::count(text.begin(), text.end(), '\n')); }

std::string JunitWithoutTimes(const std::string& dir) {
  return std::regex_replace(ReadAll(dir + "/junit.xml"), std::regex("time=\"[0-9.]+\""), "time=\"\"");
}

TEST(Run, WritesACompleteFolderAndReportsTheFailingObject) {
  const std::string dir = FreshDir("complete");
  const Suite suite = SyntheticSuite();
  const RunResults r = MustRun(suite, SyntheticPipeline({0, nullptr, true}), dir);
  for (const char* f : {"run.json", "trials.jsonl", "summary.json", "trials.csv", "junit.xml", "report.html"})
    EXPECT_TRUE(fs::exists(fs::path(dir) / f)) << f;
  ASSERT_EQ(r.units.size(), 12u);
  int failed = 0;
  for (const auto& u : r.units) failed += !u.ok;
  EXPECT_EQ(failed, 2);  // bad_mesh with both grippers; the others all ran
  // CSV: header + one row per trial per protocol.
  EXPECT_EQ(CountLines(ReadAll(dir + "/trials.csv")), 1 + static_cast<int>(r.trials.size() * suite.protocols.size()));
  // The CSV is rectangular, its numeric columns parse (what pandas.read_csv needs), it is tidy
  // (no list packed in a cell, no -1 for a missing value) and every simulated row has its pose.
  if (std::system("command -v python3 > /dev/null 2>&1") == 0) {
    const std::string check =
        "python3 -c \"import csv,sys; r=list(csv.DictReader(open(sys.argv[1]))); "
        "assert len(r) > 0 and all(None not in x for x in r); "
        "[float(x[k]) for x in r for k in ('epsilon','max_translation_m','sim_time_s','time_to_slip_s') if x[k] != '']; "
        "assert all(';' not in v and v != '-1' for x in r for v in x.values()); "
        "assert all(float(x['q_OG_w']) >= 0 for x in r if x['protocol'] != '')\" " +
        dir + "/trials.csv";
    EXPECT_EQ(std::system(check.c_str()), 0) << "trials.csv does not parse as a rectangular CSV";
  }
  const auto summary = nlohmann::json::parse(ReadAll(dir + "/summary.json"));
  EXPECT_EQ(summary["verdict"]["failed_units"], 2);
  EXPECT_EQ(summary["verdict"]["trials"], r.trials.size());
  EXPECT_GT(summary["verdict"]["trials_excluded"].get<int>(), 0);  // the unstable blowup trials
  EXPECT_FALSE(summary["verdict"]["best_metric"].get<std::string>().empty());
  EXPECT_TRUE(summary["timing"].contains("trials_per_second"));
  EXPECT_TRUE(summary["timing"]["share"].contains("simulation"));
  // The engines' versions are recorded for reproduction: Bullet in double precision, Mesa's GL.
  EXPECT_NE(summary["build"]["bullet"].get<std::string>().find("(double precision)"), std::string::npos);
  EXPECT_NE(summary["build"]["gl_version"].get<std::string>().find("Mesa"), std::string::npos);
  for (const auto& u : summary["units"])
    if (u["object"] == "bad_mesh") {
      EXPECT_FALSE(u["ok"].get<bool>());
      EXPECT_EQ(u["error_code"], "empty_mesh");
    }
  // JUnit: one case per object x gripper x protocol, errors for the failed unit, failures
  // for the unstable trials.
  const std::string junit = ReadAll(dir + "/junit.xml");
  EXPECT_NE(junit.find("tests=\"" + std::to_string(12 * suite.protocols.size()) + "\""), std::string::npos);
  EXPECT_NE(junit.find("errors=\"" + std::to_string(2 * suite.protocols.size()) + "\""), std::string::npos);
  EXPECT_NE(junit.find("failures=\"2\""), std::string::npos);  // blowup x 2 grippers, last protocol
  EXPECT_NE(junit.find("bad_mesh"), std::string::npos);
  // Every image the report references exists.
  const std::string html = ReadAll(dir + "/report.html");
  std::regex src("src=\"([^\"]+)\"");
  int images = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), src); it != std::sregex_iterator(); ++it, ++images)
    EXPECT_TRUE(fs::exists(fs::path(dir) / (*it)[1].str())) << (*it)[1].str();
  EXPECT_GT(images, 10);
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org/2000/svg"));  // no network references
  fs::remove_all(dir);
}

// docs/errors.md's no_grasp and internal, as a unit's error in the run's results: a unit that
// planned no grasp and a unit whose planning threw fail by name; the other units still run.
TEST(Run, APlanWithoutGraspsIsNoGraspAndAThrowingPlanIsInternal) {
  const std::string dir = FreshDir("no_grasp");
  Suite suite = SyntheticSuite();
  suite.objects = {{"box", "/nonexistent/box.obj", "", 1.0, ""},
                   {"ungraspable", "/nonexistent/ungraspable.obj", "", 1.0, ""},
                   {"throws", "/nonexistent/throws.obj", "", 1.0, ""}};
  suite.grippers = {"parallel_jaw"};
  const RunResults r = MustRun(suite, SyntheticPipeline(), dir);
  ASSERT_EQ(r.units.size(), 3u);
  std::map<std::string, const UnitResult*> by_object;
  for (const auto& u : r.units) by_object[u.object] = &u;
  ASSERT_EQ(by_object.size(), 3u);
  EXPECT_TRUE(by_object["box"]->ok);
  EXPECT_FALSE(by_object["ungraspable"]->ok);
  EXPECT_EQ(by_object["ungraspable"]->error_code, "no_grasp");
  EXPECT_EQ(by_object["ungraspable"]->error, "no candidate passed the geometric filters");
  EXPECT_FALSE(by_object["throws"]->ok);
  EXPECT_EQ(by_object["throws"]->error_code, "internal");
  EXPECT_EQ(by_object["throws"]->error, "planning crashed: synthetic: a broken invariant");
  for (const auto& t : r.trials) EXPECT_EQ(t.object, "box");
  const auto summary = nlohmann::json::parse(ReadAll(dir + "/summary.json"));
  EXPECT_EQ(summary["verdict"]["failed_units"], 2);
  std::set<std::string> codes;
  for (const auto& u : summary["units"]) codes.insert(u.value("error_code", ""));
  EXPECT_TRUE(codes.count("no_grasp") && codes.count("internal")) << summary["units"].dump();
  fs::remove_all(dir);
}

TEST(Run, RefusesToOverwriteARun) {
  const std::string dir = FreshDir("refuse");
  MustRun(SyntheticSuite(), SyntheticPipeline(), dir);
  RunOptions o;
  o.out_dir = dir;
  auto again = RunSuite(SyntheticSuite(), SyntheticPipeline(), o);
  ASSERT_FALSE(again.ok());
  EXPECT_EQ(again.error().code, ErrorCode::kInvalidArgument);
  fs::remove_all(dir);
}

TEST(Run, SameResultsWithOneOrTwoJobs) {
  const std::string d1 = FreshDir("jobs1"), d2 = FreshDir("jobs2");
  MustRun(SyntheticSuite(), SyntheticPipeline({2}), d1, 1);
  MustRun(SyntheticSuite(), SyntheticPipeline({2}), d2, 2);
  EXPECT_EQ(ReadAll(d1 + "/trials.csv"), ReadAll(d2 + "/trials.csv"));
  EXPECT_EQ(SummaryWithoutTiming(d1), SummaryWithoutTiming(d2));
  // The journal too, in the same order, line for line (wall_time aside).
  auto journal = [](const std::string& dir) {
    std::vector<std::string> lines;
    std::istringstream in(ReadAll(dir + "/trials.jsonl"));
    for (std::string l; std::getline(in, l);) {
      nlohmann::json j = nlohmann::json::parse(l);
      j.erase("wall_time");
      lines.push_back(j.dump());
    }
    return lines;
  };
  EXPECT_FALSE(journal(d1).empty());
  EXPECT_EQ(journal(d1), journal(d2));
  fs::remove_all(d1);
  fs::remove_all(d2);
}

TEST(Run, ShardsPartitionTheSuite) {
  const auto units = SuiteUnits(SyntheticSuite());
  std::set<std::string> seen;
  for (int k = 0; k < 5; ++k)
    for (const auto& u : ShardUnits(units, {k, 5})) EXPECT_TRUE(seen.insert(u.key).second) << u.key;
  EXPECT_EQ(seen.size(), units.size());
  EXPECT_FALSE(ParseShard("3/3").ok());
  EXPECT_FALSE(ParseShard("-1/3").ok());
  EXPECT_FALSE(ParseShard("1of3").ok());
  ASSERT_TRUE(ParseShard("2/3").ok());
  EXPECT_EQ(ParseShard("2/3")->index, 2);
}

TEST(Merge, ShardsMergeIntoTheUnshardedResult) {
  const Suite suite = SyntheticSuite();
  const std::string whole = FreshDir("whole"), merged = FreshDir("merged");
  MustRun(suite, SyntheticPipeline({0, nullptr, true}), whole);
  std::vector<std::string> shards;
  for (int k = 0; k < 3; ++k) {
    shards.push_back(FreshDir("shard" + std::to_string(k)));
    MustRun(suite, SyntheticPipeline({0, nullptr, true}), shards.back(), 1, {k, 3});
  }
  // Incomplete sets and mixed suites are refused.
  EXPECT_FALSE(MergeResultFolders({shards[0], shards[2]}, merged).ok());
  EXPECT_FALSE(MergeResultFolders({shards[0], shards[0], shards[1]}, merged).ok());
  auto r = MergeResultFolders({shards[2], shards[0], shards[1]}, merged);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_EQ(ReadAll(whole + "/trials.csv"), ReadAll(merged + "/trials.csv"));
  EXPECT_EQ(SummaryWithoutTiming(whole), SummaryWithoutTiming(merged));
  EXPECT_EQ(JunitWithoutTimes(whole), JunitWithoutTimes(merged));
  for (const auto& u : r->units)
    for (const auto& f : u.figures) EXPECT_TRUE(fs::exists(fs::path(merged) / f)) << f;
  for (const auto& d : shards) fs::remove_all(d);
  fs::remove_all(whole);
  fs::remove_all(merged);
}

// SIGKILLs a child running the suite into `dir` once trials.jsonl holds `lines` lines.
void KillRunAfter(const Suite& suite, const std::string& dir, int lines, bool resume) {
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    RunOptions o;
    o.out_dir = dir;
    o.jobs = 2;
    o.resume = resume;
    RunSuite(suite, SyntheticPipeline({40}), o);
    _exit(0);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (CountLines(ReadAll(dir + "/trials.jsonl")) < lines && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the child finished before it was killed";
}

TEST(Resume, AKilledRunKeepsItsTrialsAndResumesWithoutRedoingThem) {
  const Suite suite = SyntheticSuite();
  const std::string reference = FreshDir("resume_ref"), dir = FreshDir("resume");
  MustRun(suite, SyntheticPipeline(), reference);
  const int total = CountLines(ReadAll(reference + "/trials.jsonl"));
  // A real kill: a child process runs slowly and gets SIGKILL part way.
  KillRunAfter(suite, dir, total / 3, false);
  if (::testing::Test::HasFatalFailure()) return;
  const int kept = CountLines(ReadAll(dir + "/trials.jsonl"));
  ASSERT_GT(kept, 0);
  ASSERT_LT(kept, total);
  EXPECT_FALSE(fs::exists(fs::path(dir) / "summary.json"));
  // Units planned but not finished at the kill, and units never planned.
  int planned_unfinished = 0, unplanned = 0;
  for (const auto& u : SuiteUnits(suite)) {
    const bool finished = fs::exists(fs::path(dir) / "units" / (u.key + ".json"));
    const bool planned = fs::exists(fs::path(dir) / "units" / u.key / "planned.txt");
    planned_unfinished += planned && !finished;
    unplanned += !planned && !finished;
  }
  ASSERT_GT(planned_unfinished, 0) << "the kill should leave a planned, unfinished unit";

  std::atomic<int> simulated{0}, replanned{0}, reloaded{0};
  RunOptions o;
  o.out_dir = dir;
  o.jobs = 2;
  o.resume = true;
  SyntheticOptions counting;
  counting.simulated = &simulated;
  counting.planned = &replanned;
  counting.reloaded = &reloaded;
  auto r = RunSuite(suite, SyntheticPipeline(counting), o);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_EQ(simulated.load(), total - kept);  // only the missing trials ran
  EXPECT_EQ(reloaded.load(), planned_unfinished);  // finished plans are reused...
  EXPECT_EQ(replanned.load(), unplanned);          // ...and only the others are planned
  EXPECT_EQ(ReadAll(reference + "/trials.csv"), ReadAll(dir + "/trials.csv"));
  EXPECT_EQ(SummaryWithoutTiming(reference), SummaryWithoutTiming(dir));
  // Resuming a finished run does nothing more.
  simulated = 0;
  replanned = 0;
  reloaded = 0;
  auto again = RunSuite(suite, SyntheticPipeline(counting), o);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(simulated.load(), 0);
  EXPECT_EQ(replanned.load() + reloaded.load(), 0);
  // A different suite may not resume this folder.
  Suite other = suite;
  other.seed += 1;
  EXPECT_FALSE(RunSuite(other, SyntheticPipeline(), o).ok());
  fs::remove_all(reference);
  fs::remove_all(dir);
}

TEST(Results, TruncatedLastLineIsIgnoredOtherBadLinesAreErrors) {
  const std::string dir = FreshDir("jsonl");
  fs::create_directories(dir);
  TrialRecord t;
  t.object = "box";
  const std::string line = ToJson(t).dump();
  // Unterminated last line: torn, ignored with a warning that names the line.
  WriteFileAtomic(dir + "/a.jsonl", line + "\n" + line + "\n" + line.substr(0, 20));
  std::vector<std::string> warnings;
  auto a = ReadTrialsJsonl(dir + "/a.jsonl", &warnings);
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a->size(), 2u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("a.jsonl:3: torn last line"), std::string::npos) << warnings[0];
  // A terminated last line that is not JSON is torn too (a partial write then a newline).
  WriteFileAtomic(dir + "/c.jsonl", line + "\n" + line.substr(0, 20) + "\n");
  auto c = ReadTrialsJournal(dir + "/c.jsonl");
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->records.size(), 1u);
  EXPECT_TRUE(c->torn_tail);
  EXPECT_EQ(c->valid_bytes, line.size() + 1);
  // A complete file has no warning.
  WriteFileAtomic(dir + "/d.jsonl", line + "\n\n" + line + "\n");
  auto d = ReadTrialsJournal(dir + "/d.jsonl");
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d->records.size(), 2u);
  EXPECT_FALSE(d->torn_tail);
  EXPECT_TRUE(d->warnings.empty());
  // Bad JSON in the middle is a named error with its line.
  WriteFileAtomic(dir + "/b.jsonl", line + "\n{broken\n" + line + "\n");
  auto b = ReadTrialsJsonl(dir + "/b.jsonl");
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.error().code, ErrorCode::kUnreadableFormat);
  EXPECT_NE(b.error().message.find("b.jsonl:2:"), std::string::npos) << b.error().message;
  // A record whose field has the wrong type: a named error, not an exception.
  nlohmann::json wrong = ToJson(t);
  wrong["grasp_id"] = "seven";
  WriteFileAtomic(dir + "/e.jsonl", line + "\n" + wrong.dump() + "\n");
  auto e = ReadTrialsJsonl(dir + "/e.jsonl");
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().code, ErrorCode::kUnreadableFormat);
  EXPECT_NE(e.error().message.find("e.jsonl:2: a trial record field has the wrong type"), std::string::npos)
      << e.error().message;
  // Resume: the torn tail is cut, so the next record does not glue onto it.
  auto torn = ReadTrialsJournal(dir + "/a.jsonl");
  ASSERT_TRUE(torn.ok());
  ASSERT_TRUE(TruncateTornTail(dir + "/a.jsonl", *torn).ok());
  ASSERT_TRUE(AppendTrial(dir + "/a.jsonl", t).ok());
  auto after = ReadTrialsJournal(dir + "/a.jsonl");
  ASSERT_TRUE(after.ok()) << after.error().ToString();
  EXPECT_EQ(after->records.size(), 3u);
  EXPECT_FALSE(after->torn_tail);
  fs::remove_all(dir);
}

TEST(Resume, TornKillResumeKillResumeReadsBackCompletely) {
  const Suite suite = SyntheticSuite();
  const std::string reference = FreshDir("torn_ref"), dir = FreshDir("torn");
  MustRun(suite, SyntheticPipeline(), reference);
  const int total = CountLines(ReadAll(reference + "/trials.jsonl"));
  KillRunAfter(suite, dir, total / 4, false);
  ASSERT_TRUE(TearLastLine(dir + "/trials.jsonl"));
  KillRunAfter(suite, dir, total / 2, true);  // resumes after the torn line, killed again
  ASSERT_TRUE(TearLastLine(dir + "/trials.jsonl"));
  // Every record the file now holds reads back: the torn line was cut before appending.
  auto journal = ReadTrialsJournal(dir + "/trials.jsonl");
  ASSERT_TRUE(journal.ok()) << journal.error().ToString();
  EXPECT_TRUE(journal->torn_tail);
  RunOptions o;
  o.out_dir = dir;
  o.jobs = 2;
  o.resume = true;
  auto r = RunSuite(suite, SyntheticPipeline(), o);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_EQ(ReadAll(reference + "/trials.csv"), ReadAll(dir + "/trials.csv"));
  auto back = LoadResultsFolder(dir);
  ASSERT_TRUE(back.ok()) << back.error().ToString();
  EXPECT_EQ(static_cast<int>(back->trials.size()), total);
  EXPECT_TRUE(back->warnings.empty());
  fs::remove_all(reference);
  fs::remove_all(dir);
}

// The journal lost the last trial of a unit whose record was already written (a line torn
// after the unit finished, or a crash that kept the unit file but not the journal's tail):
// resume runs that trial again instead of counting the unit finished.
TEST(Resume, ATornTrialOfAFinishedUnitRunsAgain) {
  const Suite suite = SyntheticSuite();
  const std::string reference = FreshDir("torn_finished_ref"), dir = FreshDir("torn_finished");
  MustRun(suite, SyntheticPipeline(), reference);
  MustRun(suite, SyntheticPipeline(), dir);
  const int total = CountLines(ReadAll(reference + "/trials.jsonl"));
  ASSERT_TRUE(TearLastLine(dir + "/trials.jsonl"));
  std::atomic<int> simulated{0};
  SyntheticOptions counting;
  counting.simulated = &simulated;
  RunOptions o;
  o.out_dir = dir;
  o.jobs = 2;
  o.resume = true;
  auto r = RunSuite(suite, SyntheticPipeline(counting), o);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_EQ(simulated.load(), 1);  // only the torn trial
  EXPECT_EQ(ReadAll(reference + "/trials.csv"), ReadAll(dir + "/trials.csv"));
  auto back = LoadResultsFolder(dir);
  ASSERT_TRUE(back.ok()) << back.error().ToString();
  EXPECT_EQ(static_cast<int>(back->trials.size()), total);
  EXPECT_TRUE(back->warnings.empty());
  fs::remove_all(reference);
  fs::remove_all(dir);
}

TEST(RunFolder, ASecondRunOnALockedFolderIsRefused) {
  const std::string dir = FreshDir("locked");
  auto held = RunFolder::Open(dir);
  ASSERT_TRUE(held.ok()) << held.error().ToString();
  RunOptions o;
  o.out_dir = dir;
  auto r = RunSuite(SyntheticSuite(), SyntheticPipeline(), o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(r.error().message.find("being written by another run"), std::string::npos) << r.error().message;
  EXPECT_FALSE(fs::exists(fs::path(dir) / "run.json"));  // refused before it wrote anything
  held->reset();  // released: the folder can be run now
  EXPECT_TRUE(RunSuite(SyntheticSuite(), SyntheticPipeline(), o).ok());
  fs::remove_all(dir);
}

TEST(RunFolder, ReplacingAFinishedRunRemovesOnlyItsOwnFiles) {
  const std::string dir = FreshDir("owned");
  MustRun(SyntheticSuite(), SyntheticPipeline({0, nullptr, true}), dir);
  std::ofstream(dir + "/units/my_notes.txt") << "mine";
  fs::create_directories(dir + "/units/keepdir");
  std::ofstream(dir + "/units/keepdir/data.txt") << "mine too";
  std::ofstream(dir + "/notes.md") << "mine";
  RunOptions o;
  o.out_dir = dir;
  EXPECT_FALSE(RunSuite(SyntheticSuite(), SyntheticPipeline(), o).ok());  // kNever
  o.replace = RunOptions::Replace::kFinished;
  Suite other = SyntheticSuite();
  other.objects.resize(2);  // box and mug: the other units' files must go
  auto r = RunSuite(other, SyntheticPipeline(), o);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_EQ(ReadAll(dir + "/units/my_notes.txt"), "mine");
  EXPECT_EQ(ReadAll(dir + "/units/keepdir/data.txt"), "mine too");
  EXPECT_EQ(ReadAll(dir + "/notes.md"), "mine");
  EXPECT_FALSE(fs::exists(fs::path(dir) / "units" / "glass__parallel_jaw.json"));
  EXPECT_FALSE(fs::exists(fs::path(dir) / "units" / "glass__parallel_jaw"));
  EXPECT_TRUE(fs::exists(fs::path(dir) / "units" / "box__parallel_jaw.json"));
  // An unfinished run is replaced only with kAny.
  fs::remove(fs::path(dir) / "summary.json");
  EXPECT_FALSE(RunSuite(other, SyntheticPipeline(), o).ok());
  o.replace = RunOptions::Replace::kAny;
  EXPECT_TRUE(RunSuite(other, SyntheticPipeline(), o).ok());
  EXPECT_EQ(ReadAll(dir + "/units/my_notes.txt"), "mine");
  // A folder without a manifest (older versions) is cleared by its run.json and unit files.
  fs::remove(fs::path(dir) / "owned.txt");
  EXPECT_TRUE(RunSuite(SyntheticSuite(), SyntheticPipeline(), o).ok());
  EXPECT_EQ(ReadAll(dir + "/units/keepdir/data.txt"), "mine too");
  EXPECT_TRUE(fs::exists(fs::path(dir) / "units" / "glass__parallel_jaw.json"));
  fs::remove_all(dir);
}

TEST(Resume, RemovesOrphanTemporariesAndRefusesAnotherJob) {
  const Suite suite = SyntheticSuite();
  const std::string dir = FreshDir("orphans");
  MustRun(suite, SyntheticPipeline({0, nullptr, true}), dir);
  const std::string orphan = dir + "/units/box__parallel_jaw/.grasp.png.tmpAb12Cd";
  const std::string orphan_png = dir + "/units/box__parallel_jaw/snap_1.png.tmp123_456";
  std::ofstream(orphan) << "half";
  std::ofstream(orphan_png) << "half";
  std::ofstream(dir + "/units/keep.tmpAb12Cd") << "not a temporary of ours";
  RunOptions o;
  o.out_dir = dir;
  o.resume = true;
  ASSERT_TRUE(RunSuite(suite, SyntheticPipeline({0, nullptr, true}), o).ok());
  EXPECT_FALSE(fs::exists(orphan));
  EXPECT_FALSE(fs::exists(orphan_png));
  EXPECT_TRUE(fs::exists(dir + "/units/keep.tmpAb12Cd"));
  Suite other = suite;
  other.seed += 1;
  auto refused = RunSuite(other, SyntheticPipeline(), o);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(refused.error().message.find("belongs to another job"), std::string::npos) << refused.error().message;
  fs::remove_all(dir);
}

TEST(Run, TheFirstFailedWriteStopsTheRun) {
  const std::string dir = FreshDir("failwrite");
  fs::create_directories(fs::path(dir) / "trials.jsonl");  // every append fails (EISDIR)
  std::atomic<int> simulated{0};
  SyntheticOptions counting;
  counting.simulated = &simulated;
  RunOptions o;
  o.out_dir = dir;
  auto r = RunSuite(SyntheticSuite(), SyntheticPipeline(counting), o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kIoError);
  EXPECT_EQ(simulated.load(), 1);  // one job: the failed append of the first trial ends the run
  EXPECT_FALSE(fs::exists(fs::path(dir) / "summary.json"));
  fs::remove_all(dir);
}

TEST(Run, SummaryIsWrittenLastSoAFailedReportLeavesTheRunUnfinished) {
  const std::string dir = FreshDir("summarylast");
  fs::create_directories(fs::path(dir) / "report.html");  // the report cannot be written
  RunOptions o;
  o.out_dir = dir;
  auto r = RunSuite(SyntheticSuite(), SyntheticPipeline(), o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kIoError);
  EXPECT_TRUE(fs::exists(fs::path(dir) / "trials.csv"));
  EXPECT_FALSE(fs::exists(fs::path(dir) / "summary.json"));
  fs::remove_all(dir);
}

TEST(Results, WrongTypedFieldsInResultsFilesAreNamedErrors) {
  const std::string dir = FreshDir("typed");
  MustRun(SyntheticSuite(), SyntheticPipeline(), dir);
  auto expect_named = [&](const std::string& file, const std::string& what) {
    auto r = LoadResultsFolder(dir);
    ASSERT_FALSE(r.ok()) << file;
    EXPECT_EQ(r.error().code, ErrorCode::kUnreadableFormat) << file;
    EXPECT_NE(r.error().message.find(file), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find(what), std::string::npos) << r.error().message;
  };
  const std::string timing = ReadAll(dir + "/timing.json");
  auto tj = nlohmann::json::parse(timing);
  tj["jobs"] = "two";
  WriteFileAtomic(dir + "/timing.json", tj.dump());
  expect_named("timing.json", "\"jobs\" must be an integer, not string");
  WriteFileAtomic(dir + "/timing.json", timing);
  const std::string unit_path = dir + "/units/box__parallel_jaw.json";
  const std::string unit = ReadAll(unit_path);
  auto uj = nlohmann::json::parse(unit);
  uj["ok"] = "yes";
  WriteFileAtomic(unit_path, uj.dump());
  expect_named("box__parallel_jaw.json", "\"ok\" must be true or false");
  WriteFileAtomic(unit_path, unit);
  const std::string run = ReadAll(dir + "/run.json");
  auto rj = nlohmann::json::parse(run);
  rj["shard"]["index"] = "0";
  WriteFileAtomic(dir + "/run.json", rj.dump());
  expect_named("run.json", "\"shard\" must be");
  WriteFileAtomic(dir + "/run.json", run);
  EXPECT_TRUE(LoadResultsFolder(dir).ok());
  fs::remove_all(dir);
}

TEST(Progress, BarAndLines) {
  ProgressState s;
  s.units_done = 3;
  s.units_total = 20;
  s.trials_done = 50;
  s.trials_total = 200;
  s.elapsed_seconds = 10;
  EXPECT_DOUBLE_EQ(ProgressRate(s), 5.0);
  EXPECT_DOUBLE_EQ(ProgressEta(s), 30.0);
  const std::string bar = FormatProgressBar(s, 100);
  EXPECT_LE(bar.size(), 100u);
  EXPECT_NE(bar.find("25%"), std::string::npos);
  EXPECT_NE(bar.find("ETA 0:30"), std::string::npos);
  EXPECT_NE(FormatProgressLine(s).find("trials 50/200"), std::string::npos);
  EXPECT_EQ(FormatDuration(3725), "1:02:05");
}

}  // namespace
}  // namespace graspcheck
