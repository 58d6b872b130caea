#include "planner/settings.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include <nlohmann/json.hpp>

namespace graspcheck {

const std::vector<IntSetting>& AllIntSettings() {
  using namespace settings;
  static const std::vector<IntSetting> rows = {
      kCandidates, kSeed,  kEdges,       kThreads,          kMaxParts,  kSeeds,       kSolverIterations,
      kJobs,       kGraspsPerObject,    kGrasps,          kImageWidth, kImageHeight, kBootstrapSamples,
      kReliabilityBins, kWidth, kHeight, kSupersample, kMaxRenderPixels, kSamples, kCompression, kColumns, kCellWidth, kWrenchDirections, kPerturb};
  return rows;
}

const std::vector<RealSetting>& AllRealSettings() {
  using namespace settings;
  static const std::vector<RealSetting> rows = {kMu,       kPositionSigma, kPositionSigmaRel, kMaxStopShort,
                                                kLambdaRel, kLambda,       kScale,            kTimeStep,
                                                kDensity,  kMass,          kFriction,         kGripForce,
                                                kProgressPeriod, kDpi,          kGravity6HoldTime, kShakeDuration,
                                                kPerturbSigmaTranslation, kPerturbSigmaRotation, kPerturbSigmaFriction,
                                                kPerturbSigmaMass, kPerturbSigmaCom, kDuplicateDistance, kDuplicateAngle};
  return rows;
}

const std::vector<ChoiceSetting>& AllChoiceSettings() {
  using namespace settings;
  static const std::vector<ChoiceSetting> rows = {kContactModel, kUnits, kProtocols};
  return rows;
}

namespace {
std::string Number(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}
Error OutOfRange(const std::string& where, const std::string& what, const std::string& got) {
  return MakeError(ErrorCode::kInvalidArgument, where + " must be " + what + ", got " + got);
}
}  // namespace

std::string RangeText(const IntSetting& s) {
  return std::to_string(s.min) + ".." + (s.max == INT64_MAX ? std::string("2^63-1") : std::to_string(s.max));
}

std::string RangeText(const RealSetting& s) {
  return std::string(s.min_open ? "(" : "[") + Number(s.min) + ", " + Number(s.max) + "]";
}

Status CheckSetting(const IntSetting& s, int64_t value, const std::string& where) {
  if (value < s.min || value > s.max) return OutOfRange(where, "an integer in " + RangeText(s), std::to_string(value));
  return Ok{};
}

Status CheckSetting(const RealSetting& s, double value, const std::string& where) {
  const bool above = s.min_open ? value > s.min : value >= s.min;
  if (!std::isfinite(value) || !above || value > s.max)
    return OutOfRange(where, std::string("a number in ") + RangeText(s) + (*s.unit ? std::string(" ") + s.unit : ""),
                      Number(value));
  return Ok{};
}

Expected<int64_t> ParseSetting(const IntSetting& s, const std::string& text, const std::string& where) {
  const std::string what = "an integer in " + RangeText(s);
  if (text.empty() || text.find_first_of(" \t\n") != std::string::npos) return OutOfRange(where, what, "'" + text + "'");
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (*end != '\0') {
    // Say why a number is not accepted: 1.5 and 1e8 are numbers, but not integers as written.
    char* dend = nullptr;
    const double d = std::strtod(text.c_str(), &dend);
    if (*dend == '\0' && std::isfinite(d))
      return OutOfRange(where, what + " (written without fraction or exponent)", "'" + text + "'");
    return OutOfRange(where, what, "'" + text + "'");
  }
  if (errno == ERANGE) return OutOfRange(where, what, "'" + text + "' (beyond 64 bits)");
  if (auto st = CheckSetting(s, static_cast<int64_t>(v), where); !st) return st.error();
  return static_cast<int64_t>(v);
}

Expected<double> ParseSetting(const RealSetting& s, const std::string& text, const std::string& where) {
  char* end = nullptr;
  errno = 0;
  const double v = text.empty() ? 0.0 : std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || text.find_first_of(" \t\n") != std::string::npos)
    return OutOfRange(where, "a number in " + RangeText(s), "'" + text + "'");
  if (auto st = CheckSetting(s, v, where); !st) return st.error();
  return v;
}

Expected<std::string> ParseSetting(const ChoiceSetting& s, const std::string& text, const std::string& where) {
  std::stringstream list(s.choices);
  for (std::string c; std::getline(list, c, ',');)
    if (c == text) return text;
  std::string choices = s.choices;
  for (auto& ch : choices)
    if (ch == ',') ch = '|';
  return MakeError(ErrorCode::kInvalidArgument, where + " must be one of " + choices + ", got '" + text + "'");
}

}  // namespace graspcheck
