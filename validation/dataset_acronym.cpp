// ACRONYM HDF5 (NVlabs/acronym): grasps/transforms (N x 4 x 4, X_OA in the "acronym" frame),
// grasps/qualities/flex/object_in_gripper (N, 1 = the object stayed in the gripper in FleX),
// object/{file, scale, mass, friction, density}. Read and written with libhdf5's C API.
#include <cmath>
#include <filesystem>
#include <limits>

#include <hdf5.h>

#include "validation/dataset_grasps.h"
#include "validation/dataset_internal.h"
#include "validation/grasp_frames.h"

namespace graspcheck {
namespace {

using dataset_internal::Bad;

// Closes an HDF5 handle on scope exit.
struct H5Handle {
  hid_t id = -1;
  herr_t (*close)(hid_t) = nullptr;
  H5Handle(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  ~H5Handle() {
    if (id >= 0 && close) close(id);
  }
  H5Handle(const H5Handle&) = delete;
  H5Handle& operator=(const H5Handle&) = delete;
  bool ok() const { return id >= 0; }
};

// Silences libhdf5's error printing to stderr (a library never prints) while it lives.
struct QuietHdf5 {
  H5E_auto2_t func = nullptr;
  void* data = nullptr;
  QuietHdf5() {
    H5Eget_auto2(H5E_DEFAULT, &func, &data);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, func, data); }
};

bool Exists(hid_t file, const std::string& path) {
  // Each component must exist before the next is asked for (H5Lexists' rule).
  size_t at = 0;
  while (true) {
    at = path.find('/', at + 1);
    const std::string prefix = path.substr(0, at);
    if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (at == std::string::npos) return true;
  }
}

// A numeric dataset as doubles with its shape. Errors name the dataset.
Expected<std::vector<double>> ReadDoubles(hid_t file, const std::string& name, std::vector<hsize_t>* shape,
                                          const std::string& where) {
  H5Handle ds(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.ok()) return Bad(where + ": cannot open dataset " + name);
  H5Handle type(H5Dget_type(ds.id), H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.id);
  if (cls != H5T_FLOAT && cls != H5T_INTEGER) return Bad(where + ": " + name + " is not numeric");
  H5Handle space(H5Dget_space(ds.id), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.id);
  if (rank < 0) return Bad(where + ": " + name + ": bad dataspace");
  shape->assign(rank, 0);
  if (rank > 0) H5Sget_simple_extent_dims(space.id, shape->data(), nullptr);
  hsize_t n = 1;
  for (hsize_t s : *shape) n *= s;
  std::vector<double> v(n);
  if (n > 0 && H5Dread(ds.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    return Bad(where + ": cannot read " + name);
  return v;
}

Expected<std::optional<double>> ReadScalar(hid_t file, const std::string& name, const std::string& where) {
  if (!Exists(file, name)) return std::optional<double>();
  std::vector<hsize_t> shape;
  auto v = ReadDoubles(file, name, &shape, where);
  if (!v) return v.error();
  if (v->size() != 1) return Bad(where + ": " + name + " must hold one number");
  if (!std::isfinite((*v)[0])) return MakeError(ErrorCode::kNonFiniteValue, where + ": " + name + " is not finite");
  return std::optional<double>((*v)[0]);
}

// A string dataset or attribute value (fixed or variable length).
Expected<std::string> ReadString(hid_t file, const std::string& name, const std::string& where) {
  H5Handle ds(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.ok()) return Bad(where + ": cannot open dataset " + name);
  H5Handle type(H5Dget_type(ds.id), H5Tclose);
  if (H5Tget_class(type.id) != H5T_STRING) return Bad(where + ": " + name + " is not a string");
  H5Handle space(H5Dget_space(ds.id), H5Sclose);
  if (H5Sget_simple_extent_npoints(space.id) != 1) return Bad(where + ": " + name + " must hold one string");
  if (H5Tis_variable_str(type.id) > 0) {
    H5Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.id, H5T_VARIABLE);
    H5Tset_cset(mem.id, H5Tget_cset(type.id));
    char* s = nullptr;
    if (H5Dread(ds.id, mem.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, &s) < 0) return Bad(where + ": cannot read " + name);
    std::string out = s ? s : "";
    H5Dvlen_reclaim(mem.id, space.id, H5P_DEFAULT, &s);
    return out;
  }
  const size_t size = H5Tget_size(type.id);
  std::string buf(size, '\0');
  if (H5Dread(ds.id, type.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0) return Bad(where + ": cannot read " + name);
  return std::string(buf.c_str());
}

std::string ReadRootAttribute(hid_t file, const char* name) {
  if (H5Aexists(file, name) <= 0) return "";
  H5Handle a(H5Aopen(file, name, H5P_DEFAULT), H5Aclose);
  H5Handle type(H5Aget_type(a.id), H5Tclose);
  if (H5Tget_class(type.id) != H5T_STRING) return "";
  if (H5Tis_variable_str(type.id) > 0) {
    H5Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.id, H5T_VARIABLE);
    H5Tset_cset(mem.id, H5Tget_cset(type.id));
    char* s = nullptr;
    if (H5Aread(a.id, mem.id, &s) < 0) return "";
    std::string out = s ? s : "";
    H5free_memory(s);
    return out;
  }
  std::string buf(H5Tget_size(type.id), '\0');
  if (H5Aread(a.id, type.id, buf.data()) < 0) return "";
  return std::string(buf.c_str());
}

// Writers: each returns false on failure.
bool WriteDoubles(hid_t loc, const std::string& name, const std::vector<hsize_t>& shape, const double* data) {
  H5Handle space(shape.empty() ? H5Screate(H5S_SCALAR) : H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr),
                 H5Sclose);
  H5Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.id, 1);
  H5Handle ds(H5Dcreate2(loc, name.c_str(), H5T_IEEE_F64LE, space.id, lcpl.id, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (!ds.ok()) return false;
  return H5Dwrite(ds.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0;
}

bool WriteString(hid_t loc, const std::string& name, const std::string& value) {
  H5Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.id, H5T_VARIABLE);
  H5Tset_cset(type.id, H5T_CSET_UTF8);
  H5Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  H5Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.id, 1);
  H5Handle ds(H5Dcreate2(loc, name.c_str(), type.id, space.id, lcpl.id, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (!ds.ok()) return false;
  const char* s = value.c_str();
  return H5Dwrite(ds.id, type.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, &s) >= 0;
}

bool WriteRootAttribute(hid_t file, const char* name, const std::string& value) {
  H5Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.id, H5T_VARIABLE);
  H5Tset_cset(type.id, H5T_CSET_UTF8);
  H5Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  H5Handle a(H5Acreate2(file, name, type.id, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.ok()) return false;
  const char* s = value.c_str();
  return H5Awrite(a.id, type.id, &s) >= 0;
}

}  // namespace

Expected<DatasetGrasps> ReadAcronymGrasps(const std::string& path) {
  if (!std::filesystem::exists(path)) return MakeError(ErrorCode::kFileNotFound, path + ": no such file");
  QuietHdf5 quiet;
  if (H5Fis_hdf5(path.c_str()) <= 0) return Bad(path + ": not an HDF5 file");
  H5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.ok()) return Bad(path + ": cannot open as HDF5");
  if (!Exists(file.id, "grasps/transforms")) return Bad(path + ": no grasps/transforms (not an ACRONYM grasp file)");
  std::vector<hsize_t> shape;
  auto T = ReadDoubles(file.id, "grasps/transforms", &shape, path);
  if (!T) return T.error();
  if (shape.size() != 3 || shape[1] != 4 || shape[2] != 4)
    return Bad(path + ": grasps/transforms must be N x 4 x 4");
  DatasetGrasps d;
  const std::string frame = ReadRootAttribute(file.id, "graspcheck_frame");
  d.frame = frame.empty() ? "acronym" : frame;
  d.gripper = ReadRootAttribute(file.id, "graspcheck_gripper");
  const size_t n = shape[0];
  for (size_t k = 0; k < n; ++k) {
    auto X = dataset_internal::PoseFromRowMajor(T->data() + 16 * k, path + ": grasps/transforms[" + std::to_string(k) + "]");
    if (!X) return X.error();
    d.X_OA.push_back(*X);
  }
  const std::string label = "grasps/qualities/flex/object_in_gripper";
  if (Exists(file.id, label)) {
    std::vector<hsize_t> ls;
    auto L = ReadDoubles(file.id, label, &ls, path);
    if (!L) return L.error();
    if (L->size() != n) return Bad(path + ": " + label + " holds " + std::to_string(L->size()) + " labels for " + std::to_string(n) + " grasps");
    d.label_name = "object_in_gripper";
    d.label = *L;
  }
  if (Exists(file.id, "grasps/width")) {
    std::vector<hsize_t> ws;
    auto W = ReadDoubles(file.id, "grasps/width", &ws, path);
    if (!W) return W.error();
    if (W->size() == n) d.width = *W;
  }
  if (Exists(file.id, "object/file")) {
    auto f = ReadString(file.id, "object/file", path);
    if (!f) return f.error();
    d.object.mesh_path = *f;
    d.object.name = std::filesystem::path(*f).stem().string();
  }
  auto scale = ReadScalar(file.id, "object/scale", path);
  if (!scale) return scale.error();
  if (*scale) {
    if (!(**scale > 0)) return Bad(path + ": object/scale must be positive");
    d.object.scale = **scale;
  }
  for (auto [name, field] : {std::pair{"object/mass", &d.object.mass}, std::pair{"object/friction", &d.object.friction},
                             std::pair{"object/density", &d.object.density}}) {
    auto v = ReadScalar(file.id, name, path);
    if (!v) return v.error();
    *field = *v;
  }
  return d;
}

Status WriteAcronymGrasps(const std::string& path, const GraspExport& e, const GripperModel& model) {
  auto X_GA = DatasetFrameInPalm("acronym", model);
  if (!X_GA) return X_GA.error();
  const size_t n = e.X_OG.size();
  std::vector<double> T;
  T.reserve(16 * n);
  for (const auto& X_OG : e.X_OG) {
    const Eigen::Isometry3d X_OA = X_OG * *X_GA;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) T.push_back(X_OA.matrix()(r, c));
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto column = [&](const std::vector<double>& v) {
    std::vector<double> out(n, nan);
    for (size_t k = 0; k < n && k < v.size(); ++k) out[k] = v[k];
    return out;
  };
  std::vector<double> ids(n);
  for (size_t k = 0; k < n; ++k) ids[k] = k < e.ids.size() ? e.ids[k] : static_cast<double>(k);
  const std::string tmp = path + ".tmp";
  QuietHdf5 quiet;
  bool ok;
  {
    H5Handle file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    if (!file.ok()) return MakeError(ErrorCode::kIoError, path + ": cannot create");
    const std::vector<double> held = column(e.held), eps = column(e.epsilon), width = column(e.width);
    ok = WriteDoubles(file.id, "grasps/transforms", {n, 4, 4}, T.data()) &&
         WriteDoubles(file.id, "grasps/qualities/flex/object_in_gripper", {n}, held.data()) &&
         WriteDoubles(file.id, "grasps/qualities/graspcheck/held", {n}, held.data()) &&
         WriteDoubles(file.id, "grasps/qualities/graspcheck/epsilon", {n}, eps.data()) &&
         WriteDoubles(file.id, "grasps/ids", {n}, ids.data()) && WriteDoubles(file.id, "grasps/width", {n}, width.data()) &&
         WriteString(file.id, "object/file", e.object.mesh_path) &&
         WriteDoubles(file.id, "object/scale", {}, &e.object.scale) &&
         WriteRootAttribute(file.id, "graspcheck_gripper", e.gripper) &&
         WriteRootAttribute(file.id, "graspcheck_frame", "acronym");
    for (auto [name, field] : {std::pair{"object/mass", &e.object.mass}, std::pair{"object/friction", &e.object.friction},
                               std::pair{"object/density", &e.object.density}})
      if (ok && *field) ok = WriteDoubles(file.id, name, {}, &**field);
  }
  std::error_code ec;
  if (ok) std::filesystem::rename(tmp, path, ec);
  if (!ok || ec) {
    std::filesystem::remove(tmp, ec);
    return MakeError(ErrorCode::kIoError, path + ": cannot write the HDF5 file");
  }
  return Ok{};
}

}  // namespace graspcheck
