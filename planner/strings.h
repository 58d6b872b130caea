// Small string helpers shared by the command line, the benches, the report and the plots.
#pragma once

#include <cctype>
#include <sstream>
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

// Without leading and trailing white space.
inline std::string Trim(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  size_t i = 0;
  while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  return s.substr(i);
}

// One CSV line's cells, trimmed, empty ones kept ("a,,b," -> {"a", "", "b", ""}); no quoting.
inline std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::stringstream ss(line);
  while (std::getline(ss, cell, ',')) out.push_back(Trim(cell));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

// Text as HTML, XML or SVG content or attribute value: &, <, >, " and ' escaped.
inline std::string MarkupEscape(const std::string& in) {
  std::string out;
  for (char c : in) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace graspcheck
