#include "validation/progress.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace graspcheck {

double ProgressRate(const ProgressState& s) {
  return s.elapsed_seconds > 0 && s.trials_done > 0 ? s.trials_done / s.elapsed_seconds : 0.0;
}

double ProgressEta(const ProgressState& s) {
  if (s.eta_seconds >= 0) return s.eta_seconds;
  const double rate = ProgressRate(s);
  if (rate <= 0 || s.trials_total <= 0) return -1;
  return std::max(0, s.trials_total - s.trials_done) / rate;
}

int TerminalColumns(int fd) {
  struct winsize w {};
  if (ioctl(fd, TIOCGWINSZ, &w) == 0 && w.ws_col > 0) return w.ws_col;
  if (const char* c = std::getenv("COLUMNS")) {
    const int n = std::atoi(c);
    if (n > 0) return n;
  }
  return 80;
}

std::string FormatDuration(double seconds) {
  if (seconds < 0 || !std::isfinite(seconds)) return "?";
  const long t = std::lround(seconds);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}

double EstimateSecondsLeft(int units_to_plan, double mean_plan_seconds, int trials_to_run, double mean_trial_seconds,
                           int jobs) {
  if (units_to_plan > 0 && !(mean_plan_seconds >= 0)) return -1;
  if (trials_to_run > 0 && !(mean_trial_seconds >= 0)) return -1;
  const double work = std::max(0, units_to_plan) * std::max(0.0, mean_plan_seconds) +
                      std::max(0, trials_to_run) * std::max(0.0, mean_trial_seconds);
  return work / std::max(1, jobs);
}

namespace {
// Printable ASCII only, so that a column is a byte (names may carry anything).
std::string Ascii(const std::string& in) {
  std::string out;
  for (char c : in) out += (c >= 32 && c < 127) ? c : '?';
  return out;
}

// "mug x jaw planning 120/400" (bar) or "mug x jaw planning (120/400 candidates)" (line).
std::string Activity(const ProgressState& s, bool brief) {
  if (s.object.empty() && s.stage.empty()) return "";
  std::string a = Ascii(s.object) + (s.gripper.empty() ? "" : " x " + Ascii(s.gripper));
  if (!s.stage.empty()) a += " " + s.stage;
  if (s.units_planning > 0 && s.candidates_total > 0) {
    char buf[64];
    std::snprintf(buf, sizeof buf, brief ? " %ld/%ld" : " (%ld/%ld candidates screened)", s.candidates_screened,
                  s.candidates_total);
    a += buf;
  }
  return a;
}

double Fraction(const ProgressState& s) {
  if (s.trials_total > 0) return std::clamp(double(s.trials_done) / s.trials_total, 0.0, 1.0);
  if (s.units_total > 0) return std::clamp(double(s.units_done) / s.units_total, 0.0, 1.0);
  return 0;
}
}  // namespace

std::string FormatProgressBar(const ProgressState& s, int width) {
  char tail[160];
  std::snprintf(tail, sizeof tail, " %3d%% %d/%d units %d/%s%d trials %.1f/s ETA %s",
                static_cast<int>(std::floor(100 * Fraction(s))), s.units_done, s.units_total, s.trials_done,
                s.trials_estimated ? "~" : "", s.trials_total, ProgressRate(s), FormatDuration(ProgressEta(s)).c_str());
  const std::string t = tail;
  const int usable = std::max(1, width - 1);
  // The bar takes what the text leaves, between 10 and 30 cells; the activity what is left.
  const int cells = std::clamp(usable - static_cast<int>(t.size()) - 2, 10, 30);
  const int filled = static_cast<int>(std::floor(Fraction(s) * cells));
  std::string bar = "[" + std::string(filled, '#') + std::string(cells - filled, '.') + "]" + t;
  const std::string activity = Activity(s, /*brief=*/true);
  if (!activity.empty()) bar += " " + activity;
  if (static_cast<int>(bar.size()) > usable) bar.resize(usable);
  return bar;
}

std::string FormatProgressLine(const ProgressState& s) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "progress: objects %d/%d, trials %d/%s%d (%d%%), %.2f trials/s, elapsed %s, ETA %s",
                s.units_done, s.units_total, s.trials_done, s.trials_estimated ? "~" : "", s.trials_total,
                static_cast<int>(std::floor(100 * Fraction(s))), ProgressRate(s),
                FormatDuration(s.elapsed_seconds).c_str(), FormatDuration(ProgressEta(s)).c_str());
  const std::string activity = Activity(s, /*brief=*/false);
  return activity.empty() ? std::string(buf) : std::string(buf) + "; now: " + activity;
}

}  // namespace graspcheck
