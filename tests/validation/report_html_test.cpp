// report.html opens from disk in headless Chromium without console errors, and every image it
// references exists. Skips with a message when Debian's chromium is not installed.
#include "validation/report_html.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <set>

#include <gtest/gtest.h>

#include "tests/validation/synthetic_pipeline.h"
#include "validation/trial_verdict.h"

namespace graspcheck {
namespace {
namespace fs = std::filesystem;
using namespace graspcheck::testing;

std::string FindChromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"})
    if (access(p, X_OK) == 0) return p;
  return "";
}

std::vector<std::string> ImageSources(const std::string& html) {
  std::vector<std::string> out;
  std::regex src("<img[^>]*\\ssrc=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), src); it != std::sregex_iterator(); ++it)
    out.push_back((*it)[1].str());
  return out;
}

TEST(ReportHtml, EscapesText) { EXPECT_EQ(HtmlEscape("<a&\"b'>"), "&lt;a&amp;&quot;b&#39;&gt;"); }

TEST(ReportHtml, SelfContainedAndNamesTheWinner) {
  const std::string dir = FreshDir("report_static");
  RunOptions o;
  o.out_dir = dir;
  ASSERT_TRUE(RunSuite(SyntheticSuite(), SyntheticPipeline({0, nullptr, true}), o).ok());
  const std::string html = ReadAll(dir + "/report.html");
  // The plots are files beside the page (SVG shown, SVG and PDF at both paper widths, CSV).
  EXPECT_NE(html.find("src=\"plots/roc_2col.svg\""), std::string::npos);
  EXPECT_NE(html.find("alt=\"ROC curves\""), std::string::npos);
  for (const char* f : {"plots/roc_1col.pdf", "plots/roc_2col.pdf", "plots/roc_1col.svg", "plots/roc.csv",
                        "plots/reliability_epsilon_2col.svg"}) {
    EXPECT_TRUE(fs::exists(fs::path(dir) / f)) << f;
    EXPECT_NE(html.find(std::string("href=\"") + f + "\""), std::string::npos) << f;
  }
  // No figure from elsewhere without its source.
  EXPECT_EQ(html.find("DexGraspBench"), std::string::npos);
  // The table of contents reaches every section: each #anchor it links has its id.
  const size_t nav = html.find("<nav"), nav_end = html.find("</nav>");
  ASSERT_NE(nav, std::string::npos);
  std::regex link("href=\"#([^\"]+)\"");
  const std::string toc = html.substr(nav, nav_end - nav);
  int sections = 0;
  for (auto it = std::sregex_iterator(toc.begin(), toc.end(), link); it != std::sregex_iterator(); ++it, ++sections)
    EXPECT_NE(html.find("id=\"" + (*it)[1].str() + "\""), std::string::npos) << (*it)[1].str();
  EXPECT_GE(sections, 8);
  // And every in-page link anywhere has its target.
  for (auto it = std::sregex_iterator(html.begin(), html.end(), link); it != std::sregex_iterator(); ++it)
    EXPECT_NE(html.find("id=\"" + (*it)[1].str() + "\""), std::string::npos) << (*it)[1].str();
  for (const char* section : {"Per gripper", "Disagreements", "predicted force closure only"})
    EXPECT_NE(html.find(section), std::string::npos) << section;
  EXPECT_NE(html.find("predicts \"held in all protocols\" best"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  for (const auto& s : ImageSources(html)) {
    EXPECT_FALSE(fs::path(s).is_absolute()) << s;
    EXPECT_TRUE(fs::exists(fs::path(dir) / s)) << s;
  }
  if (!std::getenv("GRASPCHECK_KEEP_TEST_OUTPUT")) fs::remove_all(dir);  // keep it to look at the page
}

// Imported grasps: the dataset's labels against graspcheck's verdicts (DatasetAgreement, as
// validate.json has it) get their own section, listed in the contents; without labels, none.
TEST(ReportHtml, ShowsTheDatasetLabelsConfusionMatrixAndKappa) {
  RunResults r;
  r.suite.name = "validate box";
  r.suite.protocols = {"close"};
  UnitResult u;
  u.object = "box";
  u.gripper = "parallel_jaw";
  r.units = {u};
  int c[2][2] = {{0, 0}, {0, 0}};  // [label][held]
  for (int k = 0; k < 20; ++k) {
    TrialRecord t;
    t.object = "box";
    t.gripper = "parallel_jaw";
    t.grasp_id = k;
    ProtocolResult p;
    p.protocol = "close";
    t.held_all = k % 3 != 0;
    p.outcome = t.held_all ? Outcome::kHeld : Outcome::kSlipped;
    t.protocols = {p};
    t.metrics = {{"epsilon", 0.01 * k}};
    const bool label = k < 14 ? t.held_all : !t.held_all;  // 6 of 20 disagree
    t.dataset = {{"format", "acronym"}, {"label_name", "object_in_gripper"}, {"label", label ? 1.0 : 0.0}};
    ++c[label][t.held_all];
    r.trials.push_back(t);
  }
  const std::string dir = FreshDir("report_dataset");
  const std::string html = ReportHtml(r, AnalyzeRun(r), dir);
  EXPECT_NE(html.find("<a href=\"#dataset\">Dataset labels against graspcheck</a>"), std::string::npos);
  EXPECT_NE(html.find("<h2 id=\"dataset\">"), std::string::npos);
  EXPECT_NE(html.find("<code>object_in_gripper</code>"), std::string::npos);
  EXPECT_NE(html.find("<tr><td>dataset: success</td><td>" + std::to_string(c[1][1]) + "</td><td>" +
                      std::to_string(c[1][0]) + "</td></tr>"),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("<tr><td>dataset: failure</td><td>" + std::to_string(c[0][1]) + "</td><td>" +
                      std::to_string(c[0][0]) + "</td></tr>"),
            std::string::npos);
  EXPECT_NE(html.find("Raw agreement 0.70 ["), std::string::npos);  // 14 of 20
  EXPECT_NE(html.find("Cohen's &kappa; "), std::string::npos);
  for (auto& t : r.trials) t.dataset = nlohmann::json::object();
  const std::string plain = ReportHtml(r, AnalyzeRun(r), dir);
  EXPECT_EQ(plain.find("id=\"dataset\""), std::string::npos);
  EXPECT_EQ(plain.find("#dataset"), std::string::npos);
  fs::remove_all(dir);
}

TEST(ReportHtml, LoadsInHeadlessChromiumWithoutConsoleErrors) {
  const std::string chromium = FindChromium();
  if (chromium.empty()) GTEST_SKIP() << "chromium is not installed (Debian package `chromium`); report not browser-checked";
  const std::string dir = FreshDir("report_chromium");
  RunOptions o;
  o.out_dir = dir;
  ASSERT_TRUE(RunSuite(SyntheticSuite(), SyntheticPipeline({0, nullptr, true}), o).ok());
  const std::string profile = dir + "/chromium-profile";
  const std::string dom = dir + "/dom.html", log = dir + "/chromium.log";
  const std::string cmd = "timeout 120 " + chromium +
                          " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
                          " --disable-background-networking --disable-component-update --disable-sync"
                          " --user-data-dir=" + profile + " --enable-logging=stderr --v=0 --dump-dom file://" +
                          fs::absolute(dir + "/report.html").string() + " > " + dom + " 2> " + log;
  const int status = std::system(cmd.c_str());
  const std::string dumped = ReadAll(dom), messages = ReadAll(log);
  if (status != 0 && dumped.empty())
    GTEST_SKIP() << "chromium could not start here (exit " << status << "): " << messages.substr(0, 400);
  EXPECT_NE(dumped.find("graspcheck report"), std::string::npos) << "the page did not render";
  // Console messages and failed loads are logged as INFO:CONSOLE / ERR_FILE_NOT_FOUND lines.
  EXPECT_EQ(messages.find(":CONSOLE"), std::string::npos) << messages;
  EXPECT_EQ(messages.find("ERR_FILE_NOT_FOUND"), std::string::npos) << messages;
  EXPECT_EQ(messages.find("Failed to load resource"), std::string::npos) << messages;
  const auto sources = ImageSources(dumped);
  EXPECT_GT(sources.size(), 10u);
  for (const auto& s : sources) EXPECT_TRUE(fs::exists(fs::path(dir) / s)) << s;
  // Every link to a file resolves too.
  std::regex href("<a[^>]*\\shref=\"([^\"#][^\"]*)\"");
  int files = 0;
  for (auto it = std::sregex_iterator(dumped.begin(), dumped.end(), href); it != std::sregex_iterator(); ++it, ++files)
    EXPECT_TRUE(fs::exists(fs::path(dir) / (*it)[1].str())) << (*it)[1].str();
  EXPECT_GT(files, 10);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace graspcheck
