#include "planner/urdf_parse.h"

#include <cstring>
#include <exception>
#include <mutex>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

namespace graspcheck {
namespace {

class CaptureHandler : public console_bridge::OutputHandler {
 public:
  explicit CaptureHandler(UrdfParseResult* out) : out_(out) {}
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) out_->errors.push_back(text);
    else if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) out_->warnings.push_back(text);
  }

 private:
  UrdfParseResult* out_;
};

std::mutex& ConsoleBridgeMutex() {
  static std::mutex m;
  return m;
}

std::string JoinReasons(const std::vector<std::string>& items) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) out += (i ? "; " : "") + items[i];
  return out;
}

// Position just past the first `end` at or after `from`, or npos.
size_t After(const std::string& s, size_t from, const char* end) {
  const size_t k = s.find(end, from);
  return k == std::string::npos ? k : k + std::strlen(end);
}

}  // namespace

Status CheckUrdfText(const std::string& xml, const std::string& path) {
  int depth = 0;
  size_t i = 0;
  auto malformed = [&] { return MakeError(ErrorCode::kInvalidUrdf, path + ": unterminated XML markup"); };
  while ((i = xml.find('<', i)) != std::string::npos) {
    if (xml.compare(i, 4, "<!--") == 0) {
      if ((i = After(xml, i + 4, "-->")) == std::string::npos) return malformed();
      continue;
    }
    if (xml.compare(i, 9, "<![CDATA[") == 0) {
      if ((i = After(xml, i + 9, "]]>")) == std::string::npos) return malformed();
      continue;
    }
    if (xml.compare(i, 2, "<?") == 0) {
      if ((i = After(xml, i + 2, "?>")) == std::string::npos) return malformed();
      continue;
    }
    // A tag: scan to its '>' outside quoted attribute values.
    const bool closing = xml.compare(i, 2, "</") == 0;
    const bool declaration = xml.compare(i, 2, "<!") == 0;
    const size_t name_start = i + (closing ? 2 : 1);
    char quote = 0;
    int brackets = 0;  // a DOCTYPE's internal subset
    size_t k = name_start;
    for (; k < xml.size(); ++k) {
      const char c = xml[k];
      if (quote) {
        if (c == quote) quote = 0;
        continue;
      }
      if (c == '"' || c == '\'') quote = c;
      else if (c == '[') ++brackets;
      else if (c == ']') --brackets;
      else if (c == '>' && brackets <= 0) break;
    }
    if (k >= xml.size()) return malformed();
    const std::string tag = xml.substr(i, k + 1 - i);
    if (!declaration) {
      if (tag.compare(closing ? 2 : 1, 6, "xacro:") == 0 || tag.find("${") != std::string::npos)
        return MakeError(ErrorCode::kInvalidUrdf,
                         path + " is a xacro file (it has xacro: elements or ${...} expressions), not a URDF: "
                                "expand it first, e.g. `xacro " + path + " > robot.urdf`, and give that file");
      if (closing) --depth;
      else if (xml[k - 1] != '/' && ++depth > kMaxUrdfDepth)
        return MakeError(ErrorCode::kLimitExceeded, path + ": XML elements nest deeper than " +
                                                        std::to_string(kMaxUrdfDepth) + " levels");
    }
    i = k + 1;
  }
  return Ok{};
}

std::string UrdfParseResult::Reason() const {
  if (!errors.empty()) return JoinReasons(errors);
  if (!warnings.empty()) return JoinReasons(warnings);
  return "no reason given";
}

UrdfParseResult ParseUrdfCaptured(const std::string& xml) {
  UrdfParseResult result;
  if (Status st = CheckUrdfText(xml, "URDF"); !st.ok()) {
    result.errors.push_back(st.error().message);
    return result;
  }
  CaptureHandler capture(&result);
  std::lock_guard<std::mutex> lock(ConsoleBridgeMutex());
  const console_bridge::LogLevel old_level = console_bridge::getLogLevel();
  console_bridge::useOutputHandler(&capture);
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_WARN);
  try {
    result.model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    result.errors.push_back(e.what());
    result.model.reset();
  }
  console_bridge::restorePreviousOutputHandler();
  console_bridge::setLogLevel(old_level);
  return result;
}

}  // namespace graspcheck
