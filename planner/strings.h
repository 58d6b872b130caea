// Small string helpers shared by the command line and the benches.
#pragma once

#include <string>
#include <vector>

namespace graspcheck {

// "a,b,,c" -> {"a", "b", "c"}: the items between separators, empty ones dropped.
inline std::vector<std::string> SplitList(const std::string& s, char separator = ',') {
  std::vector<std::string> out;
  size_t begin = 0;
  while (begin <= s.size()) {
    size_t end = s.find(separator, begin);
    if (end == std::string::npos) end = s.size();
    if (end > begin) out.push_back(s.substr(begin, end - begin));
    begin = end + 1;
  }
  return out;
}

}  // namespace graspcheck
