// NumPy's .npy and .npz files (format version 1.0-3.0), for the datasets that exchange grasps as
// arrays (docs/datasets.md). Reads little- and big-endian float, signed/unsigned integer and bool
// arrays in C or Fortran order into doubles; writes little-endian float64 in C order. An .npz is
// a zip of .npy members (stored or deflated, as np.savez and np.savez_compressed write them).
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "planner/error.h"

namespace graspcheck {

// An n-dimensional array of doubles in C (row-major) order.
struct NpyArray {
  std::vector<size_t> shape;   // [] = a scalar (one value)
  std::vector<double> data;    // product(shape) values
  size_t size() const;         // product of shape (1 for a scalar)
};

// Parses an .npy document held in memory. `where` names it in errors.
// Errors: kUnreadableFormat (bad magic, header, dtype, or a size that disagrees with the shape).
Expected<NpyArray> ParseNpy(const std::string& bytes, const std::string& where);
// The .npy document of `a` (version 1.0, '<f8', C order).
std::string SerializeNpy(const NpyArray& a);

// Errors: kFileNotFound, kUnreadableFormat.
Expected<NpyArray> ReadNpy(const std::string& path);
// Written atomically. Errors: kIoError.
Status WriteNpy(const std::string& path, const NpyArray& a);

// Members by name without the ".npy" suffix (np.load(path)["name"]).
// Errors: kFileNotFound, kUnreadableFormat (not a zip, a member that is not an .npy).
Expected<std::map<std::string, NpyArray>> ReadNpz(const std::string& path);
// Stored (uncompressed) members, as np.savez writes. Errors: kIoError.
Status WriteNpz(const std::string& path, const std::map<std::string, NpyArray>& arrays);

}  // namespace graspcheck
