// Vector plots: readable text at print size, pages of the paper widths, CSV of what is drawn,
// and the same bytes for the same plot.
#include "render/plot.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

namespace graspcheck {
namespace {
namespace fs = std::filesystem;

Plot RocLikePlot() {
  Plot p;
  p.title = "ROC curves";
  p.x_label = "false positive rate";
  p.y_label = "true positive rate";
  p.diagonal = true;
  PlotSeries band;
  band.kind = PlotSeries::Kind::kBand;
  PlotSeries line;
  line.kind = PlotSeries::Kind::kStep;
  line.label = "epsilon 0.680";
  for (int i = 0; i <= 10; ++i) {
    const double x = i / 10.0, y = std::sqrt(x);
    band.x.push_back(x);
    band.lo.push_back(std::max(0.0, y - 0.1));
    band.hi.push_back(std::min(1.0, y + 0.1));
    line.x.push_back(x);
    line.y.push_back(y);
  }
  p.series = {band, line};
  return p;
}

TEST(NiceTicks, StepsAreOneTwoOrFiveTimesAPowerOfTen) {
  EXPECT_EQ(NiceTicks(0, 1, 6), (std::vector<double>{0, 0.2, 0.4, 0.6, 0.8, 1.0}));
  const auto t = NiceTicks(0.0036, 0.0299, 8);
  ASSERT_EQ(t.size(), 5u);
  EXPECT_NEAR(t[1] - t[0], 0.005, 1e-12);
  EXPECT_GE(t.front(), 0.0036);
  EXPECT_LE(t.back(), 0.0299 + 1e-12);
  // Evenly spaced: every gap is the same step.
  for (size_t i = 1; i < t.size(); ++i) EXPECT_NEAR(t[i] - t[i - 1], t[1] - t[0], 1e-12);
  EXPECT_EQ(NiceTicks(-1, 1, 5), (std::vector<double>{-1, -0.5, 0, 0.5, 1}));
}

TEST(FormatTick, DecimalsFollowTheStepAndNegativesUseTheMinusSign) {
  EXPECT_EQ(FormatTick(0.25, 0.25), "0.25");
  EXPECT_EQ(FormatTick(0.4, 0.2), "0.4");
  EXPECT_EQ(FormatTick(3, 1), "3");
  EXPECT_EQ(FormatTick(1e-17, 0.2), "0.0") << "every label of an axis has the same decimals";
  EXPECT_EQ(FormatTick(-0.5, 0.5), "\xE2\x88\x92" "0.5");
}

TEST(PlotSvg, TextIsTextAtPrintSizeOnAPageOfThePaperWidth) {
  for (const PlotSize& size : PaperSizes()) {
    const std::string svg = PlotSvg(RocLikePlot(), size);
    char w[64];
    std::snprintf(w, sizeof w, "width=\"%gpt\"", size.width_pt);
    EXPECT_NE(svg.find(w), std::string::npos) << size.suffix;
    std::regex font_size("font-size=\"([0-9.]+)\"");
    int texts = 0;
    for (auto it = std::sregex_iterator(svg.begin(), svg.end(), font_size); it != std::sregex_iterator(); ++it) {
      ++texts;
      EXPECT_GE(std::stod((*it)[1].str()), 7.0) << "text below 7 pt is unreadable in print";
    }
    EXPECT_GE(texts, 10) << "tick labels, axis labels and the legend are <text>";
    EXPECT_NE(svg.find(">false positive rate</text>"), std::string::npos);
    EXPECT_NE(svg.find(">epsilon 0.680</text>"), std::string::npos);
    EXPECT_NE(svg.find("font-family=\"DejaVu Sans"), std::string::npos);
  }
  EXPECT_GT(kDoubleColumn.width_pt, 2 * kSingleColumn.width_pt - 1e-9);
}

TEST(PlotPdf, OnePageOfExactlyThePaperSizeWithTheFontEmbedded) {
  for (const PlotSize& size : PaperSizes()) {
    auto pdf = PlotPdf(RocLikePlot(), size);
    ASSERT_TRUE(pdf.ok()) << pdf.error().ToString();
    EXPECT_EQ(pdf->rfind("%PDF-", 0), 0u);
    std::regex media("/MediaBox \\[ ?0 0 ([0-9.]+) ([0-9.]+) ?\\]");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(*pdf, m, media)) << "no MediaBox";
    EXPECT_NEAR(std::stod(m[1].str()), size.width_pt, 0.01);
    EXPECT_NEAR(std::stod(m[2].str()), size.height_pt, 0.01);
    EXPECT_NE(pdf->find("DejaVuSans"), std::string::npos) << "the text font is named in the PDF";
    EXPECT_NE(pdf->find("/FontFile"), std::string::npos) << "and embedded";
    // Reproducible: no wall-clock date in the bytes.
    auto again = PlotPdf(RocLikePlot(), size);
    ASSERT_TRUE(again.ok());
    EXPECT_EQ(*pdf, *again);
  }
}

TEST(PlotCsv, OneRowPerPlottedPointAndCategoriesByName) {
  const std::string csv = PlotCsv(RocLikePlot());
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "series,kind,x,y,lo,hi");
  int band = 0, step = 0;
  while (std::getline(in, line)) {
    band += line.rfind(",band,", 0) == 0;
    step += line.rfind("epsilon 0.680,step,", 0) == 0;
  }
  EXPECT_EQ(band, 11);
  EXPECT_EQ(step, 11);

  Plot bars;
  bars.x_categories = {"[0, 0.0036]", "(0.0036, 0.0299]"};
  PlotSeries b;
  b.kind = PlotSeries::Kind::kBars;
  b.label = "held";
  b.x = {0, 1};
  b.y = {0.25, 0.75};
  bars.series = {b};
  EXPECT_NE(PlotCsv(bars).find("held,bars,\"[0, 0.0036]\",0.25,,"), std::string::npos) << PlotCsv(bars);
}

TEST(WritePlotFiles, BothPaperWidthsInSvgAndPdfAndTheData) {
  const fs::path dir = fs::temp_directory_path() / "graspcheck_plot_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto names = WritePlotFiles(RocLikePlot(), dir.string(), "roc");
  ASSERT_TRUE(names.ok()) << names.error().ToString();
  EXPECT_EQ(*names, (std::vector<std::string>{"roc_1col.svg", "roc_1col.pdf", "roc_2col.svg", "roc_2col.pdf", "roc.csv"}));
  for (const auto& n : *names) EXPECT_GT(fs::file_size(dir / n), 100u) << n;
  if (!std::getenv("GRASPCHECK_KEEP_TEST_OUTPUT")) fs::remove_all(dir);  // keep it to look at the plots
}

}  // namespace
}  // namespace graspcheck
