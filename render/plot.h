// Vector plots for the report and for papers. One layout, three outputs: SVG whose text stays
// text (editable in Inkscape or Illustrator), PDF through cairo with the font embedded, and the
// plotted numbers as CSV so that a user can restyle the figure elsewhere.
//
// Sizes are in PostScript points (1/72 in). The paper sizes are the common two-column
// conference layout: a single column is 3.5 in (252 pt) wide, a double column 7.16 in (516 pt).
#pragma once

#include <string>
#include <vector>

#include "planner/error.h"

namespace graspcheck {

struct PlotSeries {
  enum class Kind {
    kLine,    // x, y joined in order
    kStep,    // x, y as a staircase (an ROC curve's empirical steps)
    kPoints,  // x, y as dots
    kBand,    // the area between lo and hi at each x (a confidence band)
    kBars,    // a bar from 0 to y at each x, `bar_width` wide; optional lo/hi error bars
  };
  Kind kind = Kind::kLine;
  std::string label;  // legend entry and CSV series name; empty: not in the legend
  int color = 0;      // index into the palette (PlotColorHex)
  bool dashed = false;
  std::vector<double> x, y;
  std::vector<double> lo, hi;  // kBand: required; kBars: optional error bars (NaN skips one)
  double bar_width = 0.7;      // kBars, in x units
};

struct Plot {
  std::string title;  // used for the SVG's accessible name and the CSV file; not drawn
  std::string x_label, y_label;
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  // When not empty, the x axis is categorical: category k is centred at x = k and labelled
  // with its string (tick labels that do not fit are rotated, never overlapped).
  std::vector<std::string> x_categories;
  enum class Legend { kNone, kLowerRight, kUpperLeft, kUpperRight };
  Legend legend = Legend::kLowerRight;
  std::vector<PlotSeries> series;
  // A dashed grey reference line from (x_min, y_min) to (x_max, y_max): chance on an ROC plot.
  bool diagonal = false;
};

struct PlotSize {
  double width_pt = 252;
  double height_pt = 189;
  double font_pt = 8;  // tick labels; axis labels and legend are this size too
  const char* suffix = "1col";
};
// 3.5 in by 2.625 in, 8 pt text; 7.16 in by 3.2 in, 9 pt text.
constexpr PlotSize kSingleColumn{252, 189, 8, "1col"};
constexpr PlotSize kDoubleColumn{516, 230, 9, "2col"};
// The report page: the double-column figure, shown at its natural size.
const std::vector<PlotSize>& PaperSizes();

// Tick positions on [lo, hi]: multiples of 1, 2 or 5 times a power of ten, at most max_ticks.
std::vector<double> NiceTicks(double lo, double hi, int max_ticks);
// A tick label with as many decimals as the tick step needs ("0.25", "1e-05"), never "-0".
std::string FormatTick(double value, double step);

// "#1f77b4"-style colour of palette entry k (8 colours, colour-blind-safe order; wraps).
std::string PlotColorHex(int k);

// SVG text (a complete document). Text is <text> in points at size.font_pt.
std::string PlotSvg(const Plot& plot, const PlotSize& size);
// PDF bytes, one page of exactly size.width_pt x size.height_pt. kRenderFailed if cairo fails.
Expected<std::string> PlotPdf(const Plot& plot, const PlotSize& size);
// CSV of every series: series,kind,x,y,lo,hi (empty cells where a column does not apply).
std::string PlotCsv(const Plot& plot);

// Writes STEM_1col.svg, STEM_1col.pdf, STEM_2col.svg, STEM_2col.pdf and STEM.csv into dir,
// each atomically. Returns the file names written (relative to dir).
Expected<std::vector<std::string>> WritePlotFiles(const Plot& plot, const std::string& dir, const std::string& stem);

}  // namespace graspcheck
