#include "render/plot.h"

#include <cairo-pdf.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "planner/file_io.h"
#include "planner/strings.h"

namespace graspcheck {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr const char* kFontFamily = "DejaVu Sans";

struct Pt {
  double x, y;
};

enum class Anchor { kStart, kMiddle, kEnd };

// The drawing primitives a plot needs. Coordinates in points, y down, origin top-left.
class Canvas {
 public:
  virtual ~Canvas() = default;
  // stroke_w <= 0: no stroke; fill_alpha <= 0: no fill.
  virtual void Path(const std::vector<Pt>& pts, bool closed, const std::string& stroke, double stroke_w, bool dashed,
                    const std::string& fill, double fill_alpha) = 0;
  virtual void Disc(Pt c, double r, const std::string& fill, double alpha) = 0;
  // (p.x, p.y) is the baseline point the anchor refers to, before rotation by rotate_deg
  // (counter-clockwise on the page, about p).
  virtual void Text(Pt p, const std::string& utf8, double size, Anchor anchor, double rotate_deg,
                    const std::string& color) = 0;
  virtual void ClipTo(double x, double y, double w, double h) = 0;
  virtual void Unclip() = 0;
};

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  std::string s = buf;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

class SvgCanvas : public Canvas {
 public:
  SvgCanvas(const PlotSize& size, const std::string& title) {
    s_ << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << Num(size.width_pt) << "pt\" height=\""
       << Num(size.height_pt) << "pt\" viewBox=\"0 0 " << Num(size.width_pt) << " " << Num(size.height_pt)
       << "\" role=\"img\" aria-label=\"" << MarkupEscape(title) << "\" font-family=\"" << kFontFamily
       << ", sans-serif\">\n<title>" << MarkupEscape(title) << "</title>\n";
  }
  void Path(const std::vector<Pt>& pts, bool closed, const std::string& stroke, double stroke_w, bool dashed,
            const std::string& fill, double fill_alpha) override {
    if (pts.empty()) return;
    s_ << "<path d=\"";
    for (size_t i = 0; i < pts.size(); ++i) s_ << (i ? "L" : "M") << Num(pts[i].x) << " " << Num(pts[i].y);
    if (closed) s_ << "Z";
    s_ << "\"";
    if (fill_alpha > 0)
      s_ << " fill=\"" << fill << "\" fill-opacity=\"" << Num(fill_alpha) << "\"";
    else
      s_ << " fill=\"none\"";
    if (stroke_w > 0) {
      s_ << " stroke=\"" << stroke << "\" stroke-width=\"" << Num(stroke_w) << "\" stroke-linejoin=\"round\"";
      if (dashed) s_ << " stroke-dasharray=\"" << Num(3 * stroke_w) << " " << Num(2 * stroke_w) << "\"";
    }
    s_ << "/>\n";
  }
  void Disc(Pt c, double r, const std::string& fill, double alpha) override {
    s_ << "<circle cx=\"" << Num(c.x) << "\" cy=\"" << Num(c.y) << "\" r=\"" << Num(r) << "\" fill=\"" << fill
       << "\" fill-opacity=\"" << Num(alpha) << "\"/>\n";
  }
  void Text(Pt p, const std::string& utf8, double size, Anchor anchor, double rotate_deg,
            const std::string& color) override {
    s_ << "<text x=\"" << Num(p.x) << "\" y=\"" << Num(p.y) << "\" font-size=\"" << Num(size) << "\"";
    if (anchor != Anchor::kStart) s_ << " text-anchor=\"" << (anchor == Anchor::kMiddle ? "middle" : "end") << "\"";
    if (rotate_deg != 0) s_ << " transform=\"rotate(" << Num(-rotate_deg) << " " << Num(p.x) << " " << Num(p.y) << ")\"";
    if (color != "#000000") s_ << " fill=\"" << color << "\"";
    s_ << ">" << MarkupEscape(utf8) << "</text>\n";
  }
  void ClipTo(double x, double y, double w, double h) override {
    ++clips_;
    s_ << "<clipPath id=\"c" << clips_ << "\"><rect x=\"" << Num(x) << "\" y=\"" << Num(y) << "\" width=\"" << Num(w)
       << "\" height=\"" << Num(h) << "\"/></clipPath><g clip-path=\"url(#c" << clips_ << ")\">\n";
  }
  void Unclip() override { s_ << "</g>\n"; }
  std::string Finish() {
    s_ << "</svg>\n";
    return s_.str();
  }

 private:
  std::ostringstream s_;
  int clips_ = 0;
};

void SetColor(cairo_t* cr, const std::string& hex, double alpha) {
  unsigned r = 0, g = 0, b = 0;
  if (hex.size() == 7) std::sscanf(hex.c_str() + 1, "%2x%2x%2x", &r, &g, &b);
  cairo_set_source_rgba(cr, r / 255.0, g / 255.0, b / 255.0, alpha);
}

class CairoCanvas : public Canvas {
 public:
  explicit CairoCanvas(cairo_t* cr) : cr_(cr) {
    cairo_select_font_face(cr_, kFontFamily, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  }
  void Path(const std::vector<Pt>& pts, bool closed, const std::string& stroke, double stroke_w, bool dashed,
            const std::string& fill, double fill_alpha) override {
    if (pts.empty()) return;
    cairo_new_path(cr_);
    cairo_move_to(cr_, pts[0].x, pts[0].y);
    for (size_t i = 1; i < pts.size(); ++i) cairo_line_to(cr_, pts[i].x, pts[i].y);
    if (closed) cairo_close_path(cr_);
    if (fill_alpha > 0) {
      SetColor(cr_, fill, fill_alpha);
      cairo_fill_preserve(cr_);
    }
    if (stroke_w > 0) {
      SetColor(cr_, stroke, 1.0);
      cairo_set_line_width(cr_, stroke_w);
      cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
      const double dash[2] = {3 * stroke_w, 2 * stroke_w};
      cairo_set_dash(cr_, dash, dashed ? 2 : 0, 0);
      cairo_stroke(cr_);
    }
    cairo_new_path(cr_);
  }
  void Disc(Pt c, double r, const std::string& fill, double alpha) override {
    cairo_new_path(cr_);
    cairo_arc(cr_, c.x, c.y, r, 0, 2 * kPi);
    SetColor(cr_, fill, alpha);
    cairo_fill(cr_);
  }
  void Text(Pt p, const std::string& utf8, double size, Anchor anchor, double rotate_deg,
            const std::string& color) override {
    cairo_save(cr_);
    cairo_set_font_size(cr_, size);
    cairo_text_extents_t e;
    cairo_text_extents(cr_, utf8.c_str(), &e);
    const double dx = anchor == Anchor::kStart ? 0 : anchor == Anchor::kMiddle ? -e.x_advance / 2 : -e.x_advance;
    cairo_translate(cr_, p.x, p.y);
    cairo_rotate(cr_, -rotate_deg * kPi / 180);
    cairo_move_to(cr_, dx, 0);
    SetColor(cr_, color, 1.0);
    cairo_show_text(cr_, utf8.c_str());
    cairo_restore(cr_);
  }
  void ClipTo(double x, double y, double w, double h) override {
    cairo_save(cr_);
    cairo_rectangle(cr_, x, y, w, h);
    cairo_clip(cr_);
  }
  void Unclip() override { cairo_restore(cr_); }

 private:
  cairo_t* cr_;
};

// Width of one line of text in points, as cairo lays it out in the PDF (the same DejaVu Sans
// the SVG names).
double TextWidth(const std::string& s, double size) {
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_A8, 1, 1);
  cairo_t* cr = cairo_create(surface);
  cairo_select_font_face(cr, kFontFamily, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  const bool ok = cairo_status(cr) == CAIRO_STATUS_SUCCESS;
  cairo_destroy(cr);
  cairo_surface_destroy(surface);
  return ok ? e.x_advance : 0.6 * size * static_cast<double>(s.size());
}

// Where the plot area sits on the page, and how data maps into it.
struct Frame {
  double left, top, width, height;
  double x0, x1, y0, y1;
  double X(double x) const { return left + (x - x0) / (x1 - x0) * width; }
  double Y(double y) const { return top + height - (y - y0) / (y1 - y0) * height; }
};

void DrawSeries(const PlotSeries& s, const Frame& f, Canvas& c) {
  const std::string color = PlotColorHex(s.color);
  const size_t n = std::min(s.x.size(), s.y.size());
  switch (s.kind) {
    case PlotSeries::Kind::kLine:
    case PlotSeries::Kind::kStep: {
      std::vector<Pt> pts;
      for (size_t i = 0; i < n; ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
        if (s.kind == PlotSeries::Kind::kStep && !pts.empty()) pts.push_back({f.X(s.x[i]), pts.back().y});
        pts.push_back({f.X(s.x[i]), f.Y(s.y[i])});
      }
      c.Path(pts, false, color, 1.2, s.dashed, "", 0);
      break;
    }
    case PlotSeries::Kind::kPoints:
      for (size_t i = 0; i < n; ++i)
        if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) c.Disc({f.X(s.x[i]), f.Y(s.y[i])}, 1.6, color, 0.7);
      break;
    case PlotSeries::Kind::kBand: {
      std::vector<Pt> pts;
      const size_t m = std::min({s.x.size(), s.lo.size(), s.hi.size()});
      for (size_t i = 0; i < m; ++i)
        if (std::isfinite(s.x[i]) && std::isfinite(s.hi[i])) pts.push_back({f.X(s.x[i]), f.Y(s.hi[i])});
      for (size_t i = m; i-- > 0;)
        if (std::isfinite(s.x[i]) && std::isfinite(s.lo[i])) pts.push_back({f.X(s.x[i]), f.Y(s.lo[i])});
      c.Path(pts, true, "", 0, false, color, 0.18);
      break;
    }
    case PlotSeries::Kind::kBars:
      for (size_t i = 0; i < n; ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
        const double xa = f.X(s.x[i] - s.bar_width / 2), xb = f.X(s.x[i] + s.bar_width / 2);
        const double base = f.Y(std::max(f.y0, 0.0)), top = f.Y(s.y[i]);
        c.Path({{xa, base}, {xa, top}, {xb, top}, {xb, base}}, true, color, 0.5, false, color, 0.55);
        if (i < s.lo.size() && i < s.hi.size() && std::isfinite(s.lo[i]) && std::isfinite(s.hi[i])) {
          const double xm = f.X(s.x[i]), w = 0.15 * (xb - xa);
          c.Path({{xm, f.Y(s.lo[i])}, {xm, f.Y(s.hi[i])}}, false, "#222222", 0.8, false, "", 0);
          c.Path({{xm - w, f.Y(s.lo[i])}, {xm + w, f.Y(s.lo[i])}}, false, "#222222", 0.8, false, "", 0);
          c.Path({{xm - w, f.Y(s.hi[i])}, {xm + w, f.Y(s.hi[i])}}, false, "#222222", 0.8, false, "", 0);
        }
      }
      break;
  }
}

void DrawPlot(const Plot& plot, const PlotSize& size, Canvas& c) {
  const double fs = size.font_pt;
  const double pad = 0.4 * fs, tick = 0.35 * fs, ascent = 0.76 * fs, descent = 0.24 * fs;
  const bool categorical = !plot.x_categories.empty();
  Frame f{};
  f.x0 = categorical ? -0.5 : plot.x_min;
  f.x1 = categorical ? static_cast<double>(plot.x_categories.size()) - 0.5 : plot.x_max;
  f.y0 = plot.y_min;
  f.y1 = plot.y_max;
  if (!(f.x1 > f.x0)) f.x1 = f.x0 + 1;
  if (!(f.y1 > f.y0)) f.y1 = f.y0 + 1;

  // Tick labels first: the margins follow from what they need.
  const std::vector<double> y_ticks = NiceTicks(f.y0, f.y1, 6);
  const double y_step = y_ticks.size() > 1 ? y_ticks[1] - y_ticks[0] : 1;
  std::vector<std::string> y_labels;
  double y_label_w = 0;
  for (double t : y_ticks) {
    y_labels.push_back(FormatTick(t, y_step));
    y_label_w = std::max(y_label_w, TextWidth(y_labels.back(), fs));
  }
  std::vector<double> x_ticks;
  std::vector<std::string> x_labels;
  if (categorical) {
    for (size_t k = 0; k < plot.x_categories.size(); ++k) {
      x_ticks.push_back(static_cast<double>(k));
      x_labels.push_back(plot.x_categories[k]);
    }
  } else {
    x_ticks = NiceTicks(f.x0, f.x1, size.width_pt > 400 ? 10 : 6);
    const double x_step = x_ticks.size() > 1 ? x_ticks[1] - x_ticks[0] : 1;
    for (double t : x_ticks) x_labels.push_back(FormatTick(t, x_step));
  }
  double x_label_w = 0;
  for (const auto& l : x_labels) x_label_w = std::max(x_label_w, TextWidth(l, fs));

  f.left = pad + fs + pad + y_label_w + tick + pad;
  const double right = std::max(2 * pad, 0.5 * TextWidth(x_labels.empty() ? "" : x_labels.back(), fs) + 2 * pad);
  f.top = pad + 0.5 * ascent + pad;  // the top y tick label is centred on the frame's edge
  f.width = size.width_pt - f.left - right;
  // Rotate the x labels when neighbours would touch.
  const double spacing = x_ticks.size() > 1 ? f.width * (x_ticks[1] - x_ticks[0]) / (f.x1 - f.x0) : f.width;
  const bool rotate = x_label_w + 0.5 * fs > spacing;
  const double rot = 35;
  const double x_labels_h =
      rotate ? x_label_w * std::sin(rot * kPi / 180) + ascent * std::cos(rot * kPi / 180) : ascent + descent;
  const double bottom = tick + pad + x_labels_h + pad + fs + pad;
  f.height = size.height_pt - f.top - bottom;

  const std::string kAxis = "#555555", kGrid = "#e2e2e2", kInk = "#000000";
  // Grid, then data clipped to the frame, then the frame and ticks on top.
  for (double t : y_ticks) c.Path({{f.left, f.Y(t)}, {f.left + f.width, f.Y(t)}}, false, kGrid, 0.4, false, "", 0);
  if (!categorical)
    for (double t : x_ticks) c.Path({{f.X(t), f.top}, {f.X(t), f.top + f.height}}, false, kGrid, 0.4, false, "", 0);
  c.ClipTo(f.left, f.top, f.width, f.height);
  if (plot.diagonal)
    c.Path({{f.X(plot.x_min), f.Y(plot.y_min)}, {f.X(plot.x_max), f.Y(plot.y_max)}}, false, "#999999", 0.8, true, "", 0);
  for (const auto& s : plot.series)
    if (s.kind == PlotSeries::Kind::kBand) DrawSeries(s, f, c);  // bands under lines
  for (const auto& s : plot.series)
    if (s.kind != PlotSeries::Kind::kBand) DrawSeries(s, f, c);
  c.Unclip();
  c.Path({{f.left, f.top}, {f.left + f.width, f.top}, {f.left + f.width, f.top + f.height}, {f.left, f.top + f.height}},
         true, kAxis, 0.6, false, "", 0);
  for (size_t i = 0; i < y_ticks.size(); ++i) {
    const double y = f.Y(y_ticks[i]);
    c.Path({{f.left - tick, y}, {f.left, y}}, false, kAxis, 0.6, false, "", 0);
    c.Text({f.left - tick - pad, y + 0.35 * fs}, y_labels[i], fs, Anchor::kEnd, 0, kInk);
  }
  const double axis_y = f.top + f.height;
  for (size_t i = 0; i < x_ticks.size(); ++i) {
    const double x = f.X(x_ticks[i]);
    c.Path({{x, axis_y}, {x, axis_y + tick}}, false, kAxis, 0.6, false, "", 0);
    if (rotate)
      c.Text({x + 0.3 * fs, axis_y + tick + pad + 0.5 * ascent}, x_labels[i], fs, Anchor::kEnd, rot, kInk);
    else
      c.Text({x, axis_y + tick + pad + ascent}, x_labels[i], fs, Anchor::kMiddle, 0, kInk);
  }
  c.Text({f.left + f.width / 2, size.height_pt - pad - descent}, plot.x_label, fs, Anchor::kMiddle, 0, kInk);
  c.Text({pad + ascent, f.top + f.height / 2}, plot.y_label, fs, Anchor::kMiddle, 90, kInk);

  // Legend: one row per labelled series, in a corner of the frame.
  std::vector<const PlotSeries*> entries;
  for (const auto& s : plot.series)
    if (!s.label.empty()) entries.push_back(&s);
  if (plot.legend == Plot::Legend::kNone || entries.empty()) return;
  const double row = 1.25 * fs, swatch = 1.6 * fs;
  double label_w = 0;
  for (const auto* s : entries) label_w = std::max(label_w, TextWidth(s->label, fs));
  const double box_w = pad + swatch + pad + label_w + pad, box_h = pad + row * entries.size() + pad * 0.5;
  const bool at_right = plot.legend != Plot::Legend::kUpperLeft;
  const bool at_top = plot.legend != Plot::Legend::kLowerRight;
  const double bx = at_right ? f.left + f.width - box_w - pad : f.left + pad;
  const double by = at_top ? f.top + pad : f.top + f.height - box_h - pad;
  c.Path({{bx, by}, {bx + box_w, by}, {bx + box_w, by + box_h}, {bx, by + box_h}}, true, "#bbbbbb", 0.4, false,
         "#ffffff", 0.85);
  for (size_t i = 0; i < entries.size(); ++i) {
    const PlotSeries& s = *entries[i];
    const double cy = by + pad + row * (i + 0.5);
    const std::string color = PlotColorHex(s.color);
    if (s.kind == PlotSeries::Kind::kPoints)
      c.Disc({bx + pad + swatch / 2, cy}, 1.6, color, 0.9);
    else if (s.kind == PlotSeries::Kind::kBand || s.kind == PlotSeries::Kind::kBars)
      c.Path({{bx + pad, cy - 0.3 * fs}, {bx + pad + swatch, cy - 0.3 * fs}, {bx + pad + swatch, cy + 0.3 * fs},
              {bx + pad, cy + 0.3 * fs}},
             true, "", 0, false, color, s.kind == PlotSeries::Kind::kBand ? 0.25 : 0.55);
    else
      c.Path({{bx + pad, cy}, {bx + pad + swatch, cy}}, false, color, 1.2, s.dashed, "", 0);
    c.Text({bx + pad + swatch + pad, cy + 0.35 * fs}, s.label, fs, Anchor::kStart, 0, kInk);
  }
}

cairo_status_t AppendToString(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

std::string CsvCell(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string CsvText(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char ch : s) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

}  // namespace

const std::vector<PlotSize>& PaperSizes() {
  static const std::vector<PlotSize> sizes = {kSingleColumn, kDoubleColumn};
  return sizes;
}

std::vector<double> NiceTicks(double lo, double hi, int max_ticks) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo) || max_ticks < 2) return {lo};
  const double raw = (hi - lo) / (max_ticks - 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw * (1 - 1e-9)) {
      step = m * mag;
      break;
    }
  // Each tick is an integer multiple of step. Below 1 the power of ten is applied as a division
  // by an exact integer, so that 3 x 0.2 prints and compares as 0.6.
  const double units = step / mag;  // 1, 2, 2.5, 5 or 10
  const double inverse = mag < 1 ? std::round(1 / mag) : 0;
  auto value = [&](double n) { return inverse > 0 ? n * units / inverse : n * units * mag; };
  std::vector<double> ticks;
  const double first = std::ceil(lo / step - 1e-9);
  for (int k = 0; k < 64; ++k) {
    const double t = value(first + k);
    if (t > hi + step * 1e-9) break;
    ticks.push_back(t == 0 ? 0.0 : t);
  }
  return ticks;
}

std::string FormatTick(double value, double step) {
  if (!std::isfinite(value)) return "";
  if (std::fabs(value) < std::fabs(step) * 1e-9) value = 0;
  const double a = std::fabs(step);
  char buf[32];
  if (a > 0 && (a < 1e-3 || a >= 1e5)) {
    std::snprintf(buf, sizeof buf, "%.2g", value);
  } else {
    int decimals = 0;
    while (decimals < 6 && a > 0 && std::fabs(std::round(a * std::pow(10, decimals)) - a * std::pow(10, decimals)) > 1e-6)
      ++decimals;
    std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  }
  std::string s = buf;
  // The minus sign is U+2212, which reads as a sign and never as a dash.
  if (s[0] == '-') s = "\xE2\x88\x92" + s.substr(1);
  return s;
}

std::string PlotColorHex(int k) {
  // Okabe and Ito's colour-blind-safe set, without its yellow (too faint on white).
  static const char* const kColors[] = {"#0072b2", "#d55e00", "#009e73", "#cc79a7",
                                        "#e69f00", "#56b4e9", "#000000", "#999999"};
  return kColors[((k % 8) + 8) % 8];
}

std::string PlotSvg(const Plot& plot, const PlotSize& size) {
  SvgCanvas c(size, plot.title);
  DrawPlot(plot, size, c);
  return c.Finish();
}

Expected<std::string> PlotPdf(const Plot& plot, const PlotSize& size) {
  std::string bytes;
  cairo_surface_t* surface = cairo_pdf_surface_create_for_stream(AppendToString, &bytes, size.width_pt, size.height_pt);
  // A fixed creation date and creator, so the same plot gives the same bytes.
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATE_DATE, "2000-01-01T00:00:00Z");
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATOR, "graspcheck");
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_TITLE, plot.title.c_str());
  cairo_t* cr = cairo_create(surface);
  {
    CairoCanvas c(cr);
    DrawPlot(plot, size, c);
  }
  cairo_show_page(cr);
  const cairo_status_t status = cairo_status(cr);
  cairo_destroy(cr);
  cairo_surface_finish(surface);
  const cairo_status_t surface_status = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS || surface_status != CAIRO_STATUS_SUCCESS)
    return Error{ErrorCode::kRenderFailed,
                 std::string("cairo: ") + cairo_status_to_string(status != CAIRO_STATUS_SUCCESS ? status : surface_status)};
  return bytes;
}

std::string PlotCsv(const Plot& plot) {
  static const char* const kKinds[] = {"line", "step", "points", "band", "bars"};
  std::ostringstream s;
  s << "series,kind,x,y,lo,hi\n";
  for (const auto& ser : plot.series) {
    const size_t n = std::max({ser.x.size(), ser.y.size(), ser.lo.size(), ser.hi.size()});
    for (size_t i = 0; i < n; ++i) {
      auto at = [&](const std::vector<double>& v) { return i < v.size() ? CsvCell(v[i]) : std::string(); };
      std::string x = at(ser.x);
      if (!plot.x_categories.empty() && i < ser.x.size()) {
        const double k = std::round(ser.x[i]);
        if (k >= 0 && k < plot.x_categories.size()) x = CsvText(plot.x_categories[static_cast<size_t>(k)]);
      }
      s << CsvText(ser.label) << "," << kKinds[static_cast<int>(ser.kind)] << "," << x << "," << at(ser.y) << ","
        << at(ser.lo) << "," << at(ser.hi) << "\n";
    }
  }
  return s.str();
}

Expected<std::vector<std::string>> WritePlotFiles(const Plot& plot, const std::string& dir, const std::string& stem) {
  namespace fs = std::filesystem;
  std::vector<std::string> written;
  auto write = [&](const std::string& name, const std::string& bytes) -> Status {
    if (auto s = WriteFileAtomic((fs::path(dir) / name).string(), bytes); !s) return s;
    written.push_back(name);
    return Ok{};
  };
  for (const PlotSize& size : PaperSizes()) {
    const std::string base = stem + "_" + size.suffix;
    if (auto s = write(base + ".svg", PlotSvg(plot, size)); !s) return s.error();
    auto pdf = PlotPdf(plot, size);
    if (!pdf) return pdf.error();
    if (auto s = write(base + ".pdf", *pdf); !s) return s.error();
  }
  if (auto s = write(stem + ".csv", PlotCsv(plot)); !s) return s.error();
  return written;
}

}  // namespace graspcheck
