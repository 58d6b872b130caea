// Frame sampling: properties of the distribution (near principal axes, perpendicular closing,
// centres within the extent, some at the COM) and bit-exact determinism per (seed, id).
#include "planner/sampling.h"

#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "planner/mass_properties.h"
#include "planner/primitives.h"

namespace graspcheck {
namespace {

using Eigen::Vector3d;

constexpr double kUnit = 1e-12;  // rounding on unit vectors

MassProperties RotatedFrame() {
  MassProperties m;
  m.volume = 1e-3;
  m.p_OScm_O = Vector3d(0.1, -0.2, 0.05);
  m.R_OP = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  return m;
}

bool SameBits(const Vector3d& a, const Vector3d& b) { return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0; }

TEST(SamplingTest, UnitDoubleIsInHalfOpenRange) {
  EXPECT_EQ(UnitDouble(0), 0.0);
  EXPECT_LT(UnitDouble(~0ull), 1.0);
  EXPECT_GT(UnitDouble(~0ull), 1.0 - 1e-15);
  EXPECT_NE(MixSeed(1, 0), MixSeed(1, 1));
  EXPECT_NE(MixSeed(1, 0), MixSeed(2, 0));
}

TEST(SamplingTest, RelativeSpreadFollowsTheTargetsExtent) {
  // position_sigma_rel: the Gaussian's sigma is a share of the extent along each principal axis,
  // so a target twice as large (same frame) gets offsets exactly twice as large.
  MassProperties mass;
  mass.volume = 1e-3;
  PrincipalExtent small, large;
  small.min_P = Vector3d(-0.01, -0.02, -0.03);
  small.max_P = Vector3d(0.01, 0.02, 0.03);
  large.min_P = 2 * small.min_P;
  large.max_P = 2 * small.max_P;
  SamplingParams p;
  p.seed = 3;
  p.position_sigma_rel = 0.05;
  double largest = 0;
  for (int id = 0; id < 200; ++id) {
    const GraspFrame a = SampleGraspFrame(mass, small, p, id), b = SampleGraspFrame(mass, large, p, id);
    EXPECT_TRUE(SameBits(2 * a.p_OCentre_O, b.p_OCentre_O)) << id;
    largest = std::max(largest, a.p_OCentre_O.cwiseAbs().cwiseQuotient(small.max_P).maxCoeff());
  }
  // 200 x 2 Gaussian draws at sigma = 5 % of the extent (10 % of the half extent): none beyond
  // 6 sigma (60 % of the half extent), and they do spread (some beyond 1 sigma).
  EXPECT_LT(largest, 0.6);
  EXPECT_GT(largest, 0.1);
}

TEST(SamplingTest, FramesFollowThePrincipalAxes) {
  const MassProperties mass = RotatedFrame();
  PrincipalExtent ext;
  ext.min_P = Vector3d(-0.1, -0.05, -0.02);
  ext.max_P = Vector3d(0.12, 0.05, 0.03);
  SamplingParams params;
  params.seed = 42;
  int at_com = 0, square = 0, untilted = 0;
  const int n = 2000;
  for (int id = 0; id < n; ++id) {
    const GraspFrame f = SampleGraspFrame(mass, ext, params, id);
    EXPECT_NEAR(f.approach_O.norm(), 1.0, kUnit);
    EXPECT_NEAR(f.closing_O.norm(), 1.0, kUnit);
    EXPECT_NEAR(f.approach_O.dot(f.closing_O), 0.0, kUnit);
    // Within max_tilt of some principal axis.
    const Vector3d a_P = mass.R_OP.transpose() * f.approach_O;
    const double best = a_P.cwiseAbs().maxCoeff();
    EXPECT_GE(best, std::cos(params.max_tilt) - kUnit);
    untilted += best > 1 - kUnit;
    // Centres: never along an untilted approach axis, within the extent, little along closing.
    const Vector3d off_P = mass.R_OP.transpose() * (f.p_OCentre_O - mass.p_OScm_O);
    int axis = 0;
    for (int k = 1; k < 3; ++k) if (std::abs(a_P[k]) > std::abs(a_P[axis])) axis = k;
    if (best > 1 - kUnit) EXPECT_NEAR(off_P[axis], 0.0, 1e-12);
    const double reach = params.extent_fraction * std::max(ext.max_P.cwiseAbs().maxCoeff(), ext.min_P.cwiseAbs().maxCoeff());
    EXPECT_LE(off_P.norm(), std::sqrt(2.0) * reach + 1e-12);
    const Vector3d c_P0 = mass.R_OP.transpose() * f.closing_O;
    EXPECT_LE(std::abs(off_P.dot(c_P0)), params.closing_offset_share * std::sqrt(2.0) * reach + 1e-12);
    at_com += off_P.norm() < 1e-12;
    // Square rotations put the closing direction at a multiple of 45 degrees from the next axis.
    const Vector3d c_P = mass.R_OP.transpose() * f.closing_O;
    if (best > 1 - kUnit) {
      const double ang = std::atan2(std::abs(c_P[(axis + 2) % 3]), std::abs(c_P[(axis + 1) % 3]));
      square += std::abs(ang - std::round(ang / (M_PI / 4)) * (M_PI / 4)) < 1e-9;
    }
  }
  // The shares are 0.25 (centre), 0.5 (untilted); 2000 draws put them within +-0.05 (5 sigma).
  EXPECT_NEAR(at_com / static_cast<double>(n), params.centre_probability, 0.05);
  EXPECT_NEAR(untilted / static_cast<double>(n), 1.0 - params.tilt_probability, 0.05);
  EXPECT_GT(square, untilted / 3);
}

TEST(SamplingTest, SameSeedSameBitsInAnyOrder) {
  const MassProperties mass = RotatedFrame();
  PrincipalExtent ext;
  ext.min_P = Vector3d(-0.1, -0.05, -0.02);
  ext.max_P = Vector3d(0.12, 0.05, 0.03);
  SamplingParams params;
  params.seed = 7;
  std::vector<GraspFrame> forward;
  for (int id = 0; id < 100; ++id) forward.push_back(SampleGraspFrame(mass, ext, params, id));
  for (int id = 99; id >= 0; --id) {
    const GraspFrame f = SampleGraspFrame(mass, ext, params, id);
    EXPECT_TRUE(SameBits(f.approach_O, forward[id].approach_O));
    EXPECT_TRUE(SameBits(f.closing_O, forward[id].closing_O));
    EXPECT_TRUE(SameBits(f.p_OCentre_O, forward[id].p_OCentre_O));
  }
  params.seed = 8;
  int differ = 0;
  for (int id = 0; id < 100; ++id) differ += !SameBits(SampleGraspFrame(mass, ext, params, id).approach_O, forward[id].approach_O) ||
                                            !SameBits(SampleGraspFrame(mass, ext, params, id).p_OCentre_O, forward[id].p_OCentre_O);
  EXPECT_GT(differ, 50);
}

TEST(SamplingTest, PrincipalExtentOfABox) {
  MassProperties mass;
  mass.volume = 0.1 * 0.2 * 0.4;
  const TriangleMesh box = MakeBoxMesh(Vector3d(0.1, 0.2, 0.4));
  const PrincipalExtent ext = ComputePrincipalExtent(box, mass);
  EXPECT_NEAR(ext.max_P.x(), 0.05, kUnit);
  EXPECT_NEAR(ext.min_P.z(), -0.2, kUnit);
}

TEST(SamplingTest, PalmRotationMapsProfileAxes) {
  GripperProfile profile;
  profile.approach_G = Vector3d::UnitZ();
  profile.closing_G = Vector3d::UnitY();
  GraspFrame f;
  f.approach_O = Vector3d(1, 1, 0).normalized();
  f.closing_O = Vector3d(0, 0, 1);
  const Eigen::Matrix3d R = PalmRotation(profile, f);
  EXPECT_NEAR((R * profile.approach_G - f.approach_O).norm(), 0, kUnit);
  EXPECT_NEAR((R * profile.closing_G - f.closing_O).norm(), 0, kUnit);
  EXPECT_NEAR(R.determinant(), 1.0, kUnit);
}

}  // namespace
}  // namespace graspcheck
