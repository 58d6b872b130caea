#include "planner/gripper_init.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <regex>
#include <set>

#include <unistd.h>

#include <urdf_model/model.h>

#include "planner/file_io.h"
#include "planner/gripper.h"
#include "planner/gripper_opening.h"
#include "planner/urdf_parse.h"

namespace graspcheck {
namespace fs = std::filesystem;
namespace {

constexpr double kSnapAngle = 10.0 * 3.14159265358979323846 / 180.0;  // rad: an axis this close to a palm axis is that axis
// A branch whose links reach less than this share of the farthest pads is no finger; nor is one
// that also ends fewer links down than the deepest pads and reaches less than kLinkageReachShare
// (the Robotiq's inner knuckles: 65 %, 2 links down against 5).
constexpr double kReachShare = 0.6;
constexpr double kLinkageReachShare = 0.8;
constexpr double kMinPadTravel = 1e-4;  // m: a pad that moves less over its joint's range cannot close

std::string Fmt(const char* format, double a, double b = 0, double c = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}

bool Movable(const urdf::Joint& j) { return j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::PRISMATIC; }

bool HasCollision(const urdf::Link& l) { return l.collision || !l.collision_array.empty(); }

// The tree of the URDF: each link's parent joint and depth (iterative, any depth).
struct Tree {
  std::map<std::string, urdf::JointConstSharedPtr> parent_joint;  // link -> joint above it (none for the root)
  std::map<std::string, int> depth;
  std::vector<urdf::LinkConstSharedPtr> order;  // depth-first, children in URDF order
};

Tree WalkTree(const urdf::ModelInterface& urdf) {
  Tree t;
  std::vector<urdf::LinkConstSharedPtr> stack = {urdf.getRoot()};
  t.depth[urdf.getRoot()->name] = 0;
  while (!stack.empty()) {
    urdf::LinkConstSharedPtr link = stack.back();
    stack.pop_back();
    t.order.push_back(link);
    // Reverse so that the first child is visited first.
    for (auto it = link->child_joints.rbegin(); it != link->child_joints.rend(); ++it) {
      urdf::LinkConstSharedPtr child = urdf.getLink((*it)->child_link_name);
      if (!child || t.depth.count(child->name)) continue;
      t.parent_joint[child->name] = *it;
      t.depth[child->name] = t.depth[link->name] + 1;
      stack.push_back(child);
    }
  }
  return t;
}

// Joints from the root down to `link`.
std::vector<urdf::JointConstSharedPtr> PathTo(const Tree& t, const std::string& link) {
  std::vector<urdf::JointConstSharedPtr> path;
  for (std::string l = link; t.parent_joint.count(l);) {
    const auto& j = t.parent_joint.at(l);
    path.push_back(j);
    l = j->parent_link_name;
  }
  std::reverse(path.begin(), path.end());
  return path;
}

// One branch of the hand: the first movable joint on a path and the deepest links with
// collision geometry below it.
struct Branch {
  std::string joint;
  std::vector<std::string> pads;
  int pad_depth = -1;
};

// package://NAME roots: for each package the URDF names, the folder holding it (its package.xml
// names it, or its folder is called so), searched upwards from the URDF's folder.
std::vector<fs::path> PackageRoots(const std::string& xml, const fs::path& urdf_dir, std::vector<std::string>* missing) {
  std::set<std::string> names;
  static const std::regex uri(R"(package://([^/"'\s]+)/)");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), uri); it != std::sregex_iterator(); ++it)
    names.insert((*it)[1].str());
  std::vector<fs::path> roots;
  for (const std::string& name : names) {
    bool found = false;
    fs::path d = fs::absolute(urdf_dir).lexically_normal();
    for (int up = 0; up < 8 && !found && !d.empty(); ++up, d = d.parent_path()) {
      std::error_code ec;
      auto names_package = [&](const fs::path& folder) {
        if (!fs::exists(folder / "package.xml", ec)) return false;
        auto manifest = ReadFile((folder / "package.xml").string());
        return folder.filename() == name ||
               (manifest && manifest->find("<name>" + name + "</name>") != std::string::npos);
      };
      if (names_package(d)) {
        roots.push_back(d.parent_path());
        found = true;
      } else if (names_package(d / name)) {
        roots.push_back(d);
        found = true;
      }
      if (d == d.root_path()) break;
    }
    if (!found) missing->push_back(name);
  }
  std::sort(roots.begin(), roots.end());
  roots.erase(std::unique(roots.begin(), roots.end()), roots.end());
  return roots;
}

std::string RelativeTo(const fs::path& p, const fs::path& dir) {
  std::error_code ec;
  const fs::path rel = fs::relative(fs::absolute(p), fs::absolute(dir), ec);
  return ec || rel.empty() ? fs::absolute(p).lexically_normal().string() : rel.string();
}

// Every finger at fraction s of its range (0 lower end, 1 upper end), finger `only` at `s_only`.
GripperConfiguration At(const GripperModel& m, double s, int only = -1, double s_only = 0) {
  GripperConfiguration q = GripperConfiguration::Zero(m.num_joints());
  for (int f = 0; f < static_cast<int>(m.profile.fingers.size()); ++f) {
    double lo = 0, hi = 0;
    FingerJointRange(m, f, &lo, &hi);
    const double t = f == only ? s_only : s;
    SetFingerJoint(m, f, lo + t * (hi - lo), &q);
  }
  return q;
}

// The palm axis within kSnapAngle of v, else v; *off is the angle to the axis snapped to.
Eigen::Vector3d Snap(const Eigen::Vector3d& v, double* off) {
  *off = -1;
  for (int k = 0; k < 3; ++k)
    for (double s : {1.0, -1.0}) {
      const Eigen::Vector3d e = s * Eigen::Vector3d::Unit(k);
      const double angle = std::acos(std::clamp(v.dot(e), -1.0, 1.0));
      if (angle < kSnapAngle) {
        *off = angle;
        return e;
      }
    }
  return v;
}

nlohmann::ordered_json Vec(const Eigen::Vector3d& v) {
  auto r = [](double x) { const double y = std::round(x * 1e6) / 1e6; return y == 0 ? 0.0 : y; };
  return {r(v.x()), r(v.y()), r(v.z())};
}

std::string AxisText(const Eigen::Vector3d& v) { return Fmt("[%.3g, %.3g, %.3g]", v.x() + 0.0, v.y() + 0.0, v.z() + 0.0); }

}  // namespace

Expected<GripperProfileGuess> GuessGripperProfile(const std::string& urdf_path, const std::string& profile_dir,
                                                  const std::string& name) {
  std::error_code ec;
  if (!fs::exists(urdf_path, ec)) return MakeError(ErrorCode::kFileNotFound, "URDF '" + urdf_path + "' does not exist");
  auto xml = ReadFile(urdf_path);
  if (!xml) return xml.error();
  const UrdfParseResult parsed = ParseUrdfCaptured(*xml);
  if (!parsed.model || !parsed.model->getRoot())
    return MakeError(ErrorCode::kInvalidUrdf, "urdfdom rejected '" + urdf_path + "': " + parsed.Reason());
  const urdf::ModelInterface& urdf = *parsed.model;
  const Tree tree = WalkTree(urdf);
  GripperProfileGuess guess;
  auto& notes = guess.notes;

  // Branches: group the deepest collision links under their first movable joint.
  std::map<std::string, Branch> branches;
  std::vector<std::string> branch_order;
  for (const auto& link : tree.order) {
    if (!HasCollision(*link)) continue;
    const auto path = PathTo(tree, link->name);
    const auto first = std::find_if(path.begin(), path.end(), [](const auto& j) { return Movable(*j); });
    if (first == path.end()) continue;
    const std::string& joint = (*first)->name;
    if (!branches.count(joint)) branch_order.push_back(joint);
    Branch& b = branches[joint];
    b.joint = joint;
    // Leaves win over their parents; deeper wins over shallower.
    const bool leaf = link->child_joints.empty();
    const int depth = tree.depth.at(link->name) + (leaf ? 1000 : 0);
    if (depth > b.pad_depth) {
      b.pad_depth = depth;
      b.pads.clear();
    }
    if (depth == b.pad_depth) b.pads.push_back(link->name);
  }
  if (branches.empty())
    return MakeError(ErrorCode::kInvalidUrdf, "gripper init: '" + urdf_path +
                                                  "' has no link with collision geometry below a revolute or prismatic "
                                                  "joint: nothing can close (a finger needs a movable joint and a pad)");

  // Where the package:// meshes live.
  std::vector<std::string> missing;
  const std::vector<fs::path> roots = PackageRoots(*xml, fs::path(urdf_path).parent_path(), &missing);
  if (!missing.empty())
    notes.push_back("package(s) " + [&] {
      std::string s;
      for (const auto& m : missing) s += (s.empty() ? "" : ", ") + m;
      return s;
    }() + " not found above the URDF: add their parent folders to package_paths, or set GRASPCHECK_PACKAGE_PATH");

  // The deepest link above every branch: the palm (a provisional one for the geometry pass).
  auto palm_of = [&](const std::vector<std::string>& joints) {
    std::vector<std::string> common;
    bool first = true;
    for (const auto& jn : joints) {
      std::vector<std::string> above = {urdf.getJoint(jn)->parent_link_name};
      for (const auto& j : PathTo(tree, above.front())) above.push_back(j->parent_link_name);
      std::sort(above.begin(), above.end());
      if (first) {
        common = above;
        first = false;
      } else {
        std::vector<std::string> both;
        std::set_intersection(common.begin(), common.end(), above.begin(), above.end(), std::back_inserter(both));
        common = both;
      }
    }
    std::string deepest = urdf.getRoot()->name;
    for (const auto& l : common)
      if (tree.depth.at(l) > tree.depth.at(deepest)) deepest = l;
    return deepest;
  };

  const std::string temp_dir =
      (fs::temp_directory_path() / ("graspcheck-init-" + std::to_string(::getpid()) + "-" +
                                    std::to_string(std::hash<std::string>{}(urdf_path + profile_dir))))
          .string();
  fs::create_directories(temp_dir, ec);
  auto load = [&](const nlohmann::ordered_json& profile) -> Expected<GripperModel> {
    nlohmann::ordered_json p = profile;
    p["urdf"] = fs::absolute(urdf_path).lexically_normal().string();
    p["package_paths"] = nlohmann::json::array();
    for (const auto& r : roots) p["package_paths"].push_back(r.string());
    const std::string path = (fs::path(temp_dir) / "guess.profile.json").string();
    if (auto s = WriteFileAtomic(path, p.dump(2) + "\n"); !s) return s.error();
    auto m = LoadGripper(path);
    fs::remove(path, ec);
    return m;
  };
  auto profile_with = [&](const std::string& palm, const std::vector<std::string>& joints, const std::vector<double>& signs) {
    nlohmann::ordered_json p;
    p["name"] = "guess";
    p["urdf"] = "";
    p["palm_link"] = palm;
    p["max_grip_force"] = 1e-300;  // a placeholder under any effort limit: the guess's comes from the efforts
    for (size_t k = 0; k < joints.size(); ++k)
      p["fingers"].push_back({{"joint", joints[k]}, {"close_direction", signs[k]}, {"pad_links", branches[joints[k]].pads}});
    return p;
  };

  // Pass 1: every branch as a finger, to measure how far each one's pads reach.
  std::vector<double> ones(branch_order.size(), 1.0);
  auto all = load(profile_with(palm_of(branch_order), branch_order, ones));
  if (!all) {
    fs::remove_all(temp_dir, ec);
    return all.error();
  }
  std::vector<Eigen::Vector3d> centre_open;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (size_t f = 0; f < branch_order.size(); ++f) {
    centre_open.push_back(PadCentre(*all, all->profile.fingers[f].pad_link_indices, At(*all, 0.5)));
    mean += centre_open.back();
  }
  mean /= static_cast<double>(branch_order.size());
  const Eigen::Vector3d toward = mean.norm() > 1e-9 ? Eigen::Vector3d(mean.normalized()) : Eigen::Vector3d::UnitZ();
  double farthest = 0;
  for (const auto& c : centre_open) farthest = std::max(farthest, c.dot(toward));
  int deepest_pad = 0;
  for (const auto& [joint, b] : branches) deepest_pad = std::max(deepest_pad, b.pad_depth);
  std::vector<std::string> finger_joints;
  for (size_t f = 0; f < branch_order.size(); ++f) {
    const double share = farthest > 0 ? centre_open[f].dot(toward) / farthest : 1.0;
    const bool shallow = branches[branch_order[f]].pad_depth < deepest_pad;
    if (branch_order.size() > 2 && (share < kReachShare || (shallow && share < kLinkageReachShare))) {
      notes.push_back("'" + branch_order[f] + "' is not a finger: its links reach " + Fmt("%.0f", 100 * share) +
                      " % as far from the palm as the farthest pads" + (shallow ? ", fewer links down than they" : "") +
                      " (a linkage or a part near the palm)");
      continue;
    }
    finger_joints.push_back(branch_order[f]);
  }
  const std::string palm = palm_of(finger_joints);
  notes.push_back("palm_link '" + palm + "': the deepest link above every finger joint");

  // Pass 2: the fingers alone; each one's close direction from its pad's motion.
  std::vector<double> signs(finger_joints.size(), 1.0);
  auto hand = load(profile_with(palm, finger_joints, signs));
  if (!hand) {
    fs::remove_all(temp_dir, ec);
    return hand.error();
  }
  const int n = static_cast<int>(finger_joints.size());
  if (n < 2) {
    fs::remove_all(temp_dir, ec);
    return MakeError(ErrorCode::kInvalidUrdf, "gripper init: '" + urdf_path + "' has one finger ('" + finger_joints.front() +
                                                  "'); a profile needs two pads that close on each other: write it by hand "
                                                  "(docs/gripper_profile.md)");
  }
  for (int f = 0; f < n; ++f) {
    const auto& pads = hand->profile.fingers[f].pad_link_indices;
    // The other pads' centre, all at mid-range.
    Eigen::Vector3d target = Eigen::Vector3d::Zero();
    for (int o = 0; o < n; ++o)
      if (o != f) target += PadCentre(*hand, hand->profile.fingers[o].pad_link_indices, At(*hand, 0.5));
    target /= (n - 1);
    const Eigen::Vector3d lo = PadCentre(*hand, pads, At(*hand, 0.5, f, 0.0));
    const Eigen::Vector3d hi = PadCentre(*hand, pads, At(*hand, 0.5, f, 1.0));
    const double d_lo = (lo - target).norm(), d_hi = (hi - target).norm();
    if (std::fabs(d_hi - d_lo) < kMinPadTravel) {
      fs::remove_all(temp_dir, ec);
      return MakeError(ErrorCode::kInvalidUrdf,
                       "gripper init: finger '" + finger_joints[f] + "' cannot close: over its whole range its pad(s) move " +
                           Fmt("%.2g mm", 1e3 * std::fabs(d_hi - d_lo)) + " towards the other pads");
    }
    signs[f] = d_hi < d_lo ? 1.0 : -1.0;
    const GripperJoint& j = hand->joints[hand->profile.fingers[f].joint_index];
    notes.push_back("finger " + std::to_string(f + 1) + ": joint '" + finger_joints[f] + "' (" +
                    (j.type == GripperJoint::Type::kPrismatic ? "prismatic" : "revolute") +
                    (j.mimic_of >= 0 ? ", a mimic of '" + hand->joints[DriverOf(*hand, hand->profile.fingers[f].joint_index).joint].name + "'" : std::string()) +
                    "), pad(s) " + nlohmann::json(branches[finger_joints[f]].pads).dump() + "; close_direction " +
                    (signs[f] > 0 ? "+1" : "-1") + ": the pad comes " + Fmt("%.1f mm", 1e3 * std::fabs(d_hi - d_lo)) +
                    " closer to the other pads towards the " + (signs[f] > 0 ? "upper" : "lower") + " limit");
  }

  // Pass 3: the profile as guessed, loaded as the user will load it.
  nlohmann::ordered_json p = profile_with(palm, finger_joints, signs);
  auto model = load(p);
  fs::remove_all(temp_dir, ec);
  if (!model) return model.error();
  const GripperConfiguration q_open = OpenConfiguration(*model), q_closed = ClosedConfiguration(*model);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> pad_open;
  for (int f = 0; f < n; ++f) {
    centre += PadCentre(*model, model->profile.fingers[f].pad_link_indices, q_closed);
    pad_open.push_back(PadCentre(*model, model->profile.fingers[f].pad_link_indices, q_open));
  }
  centre /= n;
  if (centre.norm() < 1e-6)
    return MakeError(ErrorCode::kInvalidUrdf, "gripper init: the pads close on the palm origin; the approach axis "
                                              "cannot be read from the geometry: write it by hand");
  double off = 0;
  const Eigen::Vector3d approach = Snap(centre.normalized(), &off);
  notes.push_back("approach_axis " + AxisText(approach) + ": from the palm origin to the closed pads' centre" +
                  (off >= 0 ? Fmt(" (snapped to the palm axis %.1f deg away)", off * 180 / 3.14159265358979323846) : ""));
  Eigen::Vector3d closing = Eigen::Vector3d::UnitY();
  {
    Eigen::Vector3d others = Eigen::Vector3d::Zero();
    for (int f = 1; f < n; ++f) others += pad_open[f];
    others /= (n - 1);
    Eigen::Vector3d v = pad_open[0] - others;
    v -= v.dot(approach) * approach;
    if (v.norm() > 1e-9) {
      closing = Snap(v.normalized(), &off);
      notes.push_back("closing_axis " + AxisText(closing) + ": from the other pads to finger 1's, across the approach" +
                      (off >= 0 ? Fmt(" (snapped, %.1f deg away)", off * 180 / 3.14159265358979323846) : ""));
    }
  }
  if (std::fabs(closing.dot(approach)) > 1e-6) {  // a snapped closing axis along the approach
    closing = approach.unitOrthogonal();
    notes.push_back("closing_axis set perpendicular to the approach: check it");
  }
  // Grip force: the default, unless a finger joint's URDF effort cannot give it.
  double grip = GripperProfile{}.max_grip_force;
  std::string grip_why = "the default";
  for (int f = 0; f < n; ++f) {
    std::string joint;
    const double force = PadForceFromEffort(*model, f, &joint);
    if (force < grip) {
      const GripperJoint& j = model->joints[model->FindJoint(joint)];
      grip = force;
      grip_why = "joint '" + j.name + "''s URDF effort " + Fmt("%.3g", j.effort) +
                 (j.type == GripperJoint::Type::kPrismatic ? " N" : " N m at its pad's lever arm");
    }
  }
  const double opening = PadOpening(*model, q_open);
  notes.push_back("max_grip_force " + Fmt("%.3g N", grip) + ": " + grip_why + "; max_opening " + Fmt("%.1f mm", 1e3 * opening) +
                  ": the pads' opening at the open limit");

  const fs::path dir = profile_dir.empty() ? fs::path(".") : fs::path(profile_dir);
  nlohmann::ordered_json out;
  out["name"] = name.empty() ? (urdf.getName().empty() ? fs::path(urdf_path).stem().string() : urdf.getName()) : name;
  out["comment"] = "Written by graspcheck gripper init from " + fs::path(urdf_path).filename().string() +
                   ": check every guess (graspcheck render gripper PROFILE --axes).";
  out["urdf"] = RelativeTo(urdf_path, dir);
  if (!roots.empty()) {
    out["package_paths"] = nlohmann::json::array();
    for (const auto& r : roots) out["package_paths"].push_back(RelativeTo(r, dir));
  }
  out["palm_link"] = palm;
  out["fingers"] = p["fingers"];
  out["approach_axis"] = Vec(approach);
  out["closing_axis"] = Vec(closing);
  out["max_grip_force"] = std::floor(grip * 1000) / 1000;  // down: never above what the effort gives
  out["friction"] = GripperProfile{}.friction;
  out["pregrasp_distance"] = GripperProfile{}.pregrasp_distance;
  out["max_opening"] = std::round(opening * 1e5) / 1e5;
  guess.profile = std::move(out);
  for (const auto& w : model->warnings) notes.push_back("loader: " + w);
  return guess;
}

}  // namespace graspcheck
