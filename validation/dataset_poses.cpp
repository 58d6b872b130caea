// Plain N x 4 x 4 poses: an .npy (float32 or float64) of X_OG, or a CSV whose header names m00..m33
// (row r, column c of each 4 x 4) and optionally `label` and `width` (m); '#' lines are comments.
// The poses are palm poses (frame "palm") unless the caller names another frame.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <sstream>

#include "planner/file_io.h"
#include "planner/strings.h"
#include "validation/dataset_grasps.h"
#include "validation/dataset_internal.h"
#include "validation/npy_io.h"

namespace graspcheck {
namespace {

using dataset_internal::Bad;

Expected<DatasetGrasps> ReadPoseCsv(const std::string& path) {
  auto text = ReadFile(path);
  if (!text) return text.error();
  DatasetGrasps d;
  d.frame = "palm";
  std::stringstream ss(*text);
  std::string line;
  std::map<std::string, int> col;
  int line_no = 0;
  while (std::getline(ss, line)) {
    ++line_no;
    line = Trim(line);
    if (line.empty() || line[0] == '#') continue;
    const auto cells = SplitCsv(line);
    if (col.empty()) {
      for (size_t k = 0; k < cells.size(); ++k) {
        std::string name = Trim(cells[k]);
        std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
        col[name] = static_cast<int>(k);
      }
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
          if (!col.count("m" + std::to_string(r) + std::to_string(c)))
            return Bad(path + ": the CSV header must name m00..m33 (missing m" + std::to_string(r) + std::to_string(c) + ")");
      if (col.count("label")) d.label_name = "label";
      continue;
    }
    const std::string where = path + ":" + std::to_string(line_no);
    auto get = [&](const std::string& name, double* v) -> bool {
      const int k = col[name];
      if (k >= static_cast<int>(cells.size())) return false;
      const std::string cell = Trim(cells[k]);
      if (cell.empty()) {
        *v = std::nan("");
        return true;
      }
      try {
        size_t used = 0;
        *v = std::stod(cell, &used);
        return used == cell.size();
      } catch (...) {
        return false;
      }
    };
    double m[16];
    for (int i = 0; i < 16; ++i)
      if (!get("m" + std::to_string(i / 4) + std::to_string(i % 4), &m[i]) || std::isnan(m[i]))
        return Bad(where + ": expected a number in m" + std::to_string(i / 4) + std::to_string(i % 4));
    auto X = dataset_internal::PoseFromRowMajor(m, where);
    if (!X) return X.error();
    d.X_OA.push_back(*X);
    double label = std::nan(""), width = std::nan("");
    if (col.count("label") && !get("label", &label)) return Bad(where + ": bad label");
    if (col.count("width") && !get("width", &width)) return Bad(where + ": bad width");
    if (col.count("label")) d.label.push_back(label);
    d.width.push_back(width);
  }
  if (col.empty()) return Bad(path + ": empty pose file");
  return d;
}

}  // namespace

Expected<DatasetGrasps> ReadPoseGrasps(const std::string& path) {
  const bool csv = path.size() >= 4 && path.compare(path.size() - 4, 4, ".csv") == 0;
  if (csv) return ReadPoseCsv(path);
  auto a = ReadNpy(path);
  if (!a) return a.error();
  if (a->shape.size() != 3 || a->shape[1] != 4 || a->shape[2] != 4) return Bad(path + ": a pose array is N x 4 x 4");
  DatasetGrasps d;
  d.frame = "palm";
  for (size_t k = 0; k < a->shape[0]; ++k) {
    auto X = dataset_internal::PoseFromRowMajor(a->data.data() + 16 * k, path + ": pose " + std::to_string(k));
    if (!X) return X.error();
    d.X_OA.push_back(*X);
  }
  return d;
}

}  // namespace graspcheck
