// Progress of a run, and its two renderings: a terminal bar with ETA, and plain lines for
// logs. Formatting only; the CLI decides where (and whether) to print.
#pragma once

#include <string>

namespace graspcheck {

struct ProgressState {
  int units_done = 0;
  int units_total = 0;
  int trials_done = 0;
  int trials_total = 0;      // estimate until every unit is planned (see trials_estimated)
  bool trials_estimated = false;
  double elapsed_seconds = 0;
  // What the run does now: the unit most recently started ("mug x franka_hand") and its
  // stage ("planning", "simulating", "rendering"); how many units are being planned, and
  // the candidates they have screened of those they generate.
  std::string object, gripper, stage;
  int units_planning = 0;
  long candidates_screened = 0;
  long candidates_total = 0;
  // Seconds left from the measured cost of the units planned and the trials simulated so
  // far (this session), spread over the workers; < 0 while nothing has been measured.
  double eta_seconds = -1;
};

// Trials per second so far (0 before the first trial).
double ProgressRate(const ProgressState& s);

// Seconds left: eta_seconds when the run measured it, else from the trial rate; < 0 when
// unknown.
double ProgressEta(const ProgressState& s);

// The ETA from measured costs: units still to plan at the mean plan time, trials still to
// simulate at the mean trial time, over `jobs` workers. < 0 when a needed mean is unknown.
double EstimateSecondsLeft(int units_to_plan, double mean_plan_seconds, int trials_to_run, double mean_trial_seconds,
                           int jobs);

// "[#####.....]  42% 3/20 units 120/290 trials 5.1/s ETA 0:33 mug x jaw planning 120/400",
// at most `width` - 1 columns (the last column of a terminal wraps on some), ASCII only.
std::string FormatProgressBar(const ProgressState& s, int width);

// "progress: objects 3/20, trials 120/290 (41%), 5.10 trials/s, elapsed 0:24, ETA 0:33; now: mug
// x jaw planning (120/400 candidates)", for logs (one line, however long).
std::string FormatProgressLine(const ProgressState& s);

// The width of the terminal on file descriptor fd (TIOCGWINSZ), else $COLUMNS, else 80.
int TerminalColumns(int fd);

// "1:05" style durations.
std::string FormatDuration(double seconds);

}  // namespace graspcheck
