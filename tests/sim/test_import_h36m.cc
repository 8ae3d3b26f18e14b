// Human3.6M expmap import: the spec's section-9 plausibility checks on S1 walking_1.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "../test_util.h"
#include "motron/error.h"
#include "motron/kinematics.h"
#include "motron/sim/file_reader.h"
#include "motron/sim/mocap_import.h"

namespace motron::sim {
namespace {

// Std of the distance of points from their least-squares plane, and the plane normal.
double plane_std(const std::vector<Vec3d>& pts, Vec3d* normal) {
  Vec3d mean = Vec3d::Zero();
  for (const Vec3d& p : pts) mean += p;
  mean /= double(pts.size());
  Mat3d cov = Mat3d::Zero();
  for (const Vec3d& p : pts) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Mat3d> es(cov / double(pts.size()));
  *normal = es.eigenvectors().col(0);
  return std::sqrt(es.eigenvalues()[0]);
}

double stddev(const std::vector<double>& v) {
  double m = 0, s = 0;
  for (double x : v) m += x;
  m /= double(v.size());
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / double(v.size()));
}

TEST(ImportH36m, WalkingPlausibility) {
  MOTRON_REQUIRE_SHARED(path, "h36m/S1/walking_1.txt.gz");
  H36mLevelling lev;
  const Clip clip = import_h36m(path, &lev);
  EXPECT_EQ(clip.num_frames(), 3476);
  EXPECT_EQ(clip.fps, 50.0);
  EXPECT_EQ(clip.skeleton.name, "h36m");
  EXPECT_EQ(lev.method, H36mLevelling::Method::kFootPlane);
  EXPECT_NEAR(lev.tilt_deg, 22.0, 3.0);  // spec: floor normal tilted 22 deg from +y

  // Root path: planar (hip bob ~14 mm) and, after levelling, horizontal.
  Vec3d n;
  const double bob = plane_std(clip.root_translation, &n);
  EXPECT_LT(bob, 0.02);
  EXPECT_GT(bob, 0.008);
  EXPECT_GT(std::abs(n.z()), 0.995);
  // Spans about 3.5 x 1.9 m.
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const Vec3d& t : clip.root_translation) {
    lo = lo.cwiseMin(t.head<2>());
    hi = hi.cwiseMax(t.head<2>());
  }
  const Eigen::Vector2d span = hi - lo;
  EXPECT_NEAR(std::max(span.x(), span.y()), 3.5, 0.6);
  EXPECT_NEAR(std::min(span.x(), span.y()), 1.9, 0.6);

  // Speed 0.69 m/s.
  double dist = 0;
  for (int f = 1; f < clip.num_frames(); ++f)
    dist += (clip.root_translation[f] - clip.root_translation[f - 1]).norm();
  EXPECT_NEAR(dist / clip.duration(), 0.69, 0.03);

  // The lower toe stays on the floor (z = 0) within a few mm std.
  std::vector<double> toe;
  for (int f = 0; f < clip.num_frames(); ++f) {
    const std::vector<Vec3d> p = clip_frame_positions(clip, f);
    toe.push_back(std::min(p[5].z(), p[10].z()));  // toe tips
  }
  double mean = 0;
  for (double z : toe) mean += z;
  mean /= double(toe.size());
  EXPECT_LT(stddev(toe), 0.008);
  EXPECT_NEAR(mean, 0.0, 0.02);

  // Heading: on the straight stretches the root's forward axis (+z of the rest skeleton)
  // follows the walking direction (spec: within about 15 degrees).
  std::vector<double> err;
  for (int f = 25; f + 25 < clip.num_frames(); ++f) {
    const Vec3d v = clip.root_translation[f + 25] - clip.root_translation[f - 25];  // per second
    if (v.head<2>().norm() < 0.5) continue;
    const Vec3d fwd = quat_rotate<double>(clip.rotation(f, 0), Vec3d::UnitZ());
    err.push_back(std::abs(wrap_angle(std::atan2(fwd.y(), fwd.x()) - std::atan2(v.y(), v.x()))));
  }
  ASSERT_GT(err.size(), 1000u);
  std::sort(err.begin(), err.end());
  EXPECT_LT(err[err.size() / 2] * 180 / M_PI, 15.0);
  // It turns round at each end of the walkway: the heading covers both directions.
  double min_cos = 1;
  const Vec3d fwd0 = quat_rotate<double>(clip.rotation(0, 0), Vec3d::UnitZ());
  for (int f = 0; f < clip.num_frames(); ++f)
    min_cos = std::min(min_cos, fwd0.dot(quat_rotate<double>(clip.rotation(f, 0), Vec3d::UnitZ())));
  EXPECT_LT(min_cos, -0.8);

  // The hips are about 0.9 m above the floor, the head well above.
  const std::vector<Vec3d> p0 = clip_frame_positions(clip, 100);
  EXPECT_NEAR(p0[0].z(), 0.92, 0.1);
  EXPECT_GT(p0[15].z(), 1.5);
}

TEST(ImportH36m, JointRotationsAreExpOfNegatedTriplets) {
  MOTRON_REQUIRE_SHARED(path, "h36m/S1/walking_1.txt.gz");
  const Clip clip = import_h36m(path);
  // Independent parse of line 101 (frame 100).
  std::istringstream in(read_file_contents(path));
  std::string line;
  for (int i = 0; i <= 100; ++i) std::getline(in, line);
  std::vector<double> v;
  std::stringstream ss(line);
  std::string tok;
  while (std::getline(ss, tok, ',')) v.push_back(std::stod(tok));
  ASSERT_EQ(v.size(), 99u);
  for (int j = 1; j < 32; ++j) {
    const Quatd expect =
        quat_exp<double>(-Vec3d(v[3 * (j + 1)], v[3 * (j + 1) + 1], v[3 * (j + 1) + 2]));
    const Quatd got = clip.rotation(100, j);
    EXPECT_NEAR(std::abs(got.dot(expect)), 1.0, 1e-12) << "joint " << j;
  }
  // Sign continuity per joint.
  for (int f = 1; f < clip.num_frames(); ++f)
    for (int j = 0; j < 32; ++j) ASSERT_GE(clip.rotation(f, j).dot(clip.rotation(f - 1, j)), 0.0);
}

TEST(ImportH36m, NearStaticClipIsLevelledSensibly) {
  MOTRON_REQUIRE_SHARED(path, "h36m/S1/sitting_1.txt.gz");
  H36mLevelling lev;
  const Clip clip = import_h36m(path, &lev);
  EXPECT_TRUE(lev.method == H36mLevelling::Method::kBodyUp ||
              lev.method == H36mLevelling::Method::kToePoints);
  EXPECT_LT(lev.tilt_deg, 45.0);
  // Feet on the floor, head above the hips.
  std::vector<double> low;
  for (int f = 0; f < clip.num_frames(); f += 10) {
    const std::vector<Vec3d> p = clip_frame_positions(clip, f);
    low.push_back(std::min({p[4].z(), p[5].z(), p[9].z(), p[10].z()}));
    EXPECT_GT(p[15].z(), p[0].z() + 0.2);
  }
  std::sort(low.begin(), low.end());
  EXPECT_NEAR(low[low.size() / 2], 0.0, 0.03);
}

// ---------------------------------------------------------------- the line parser, on text

// One line of 99 values: zero root increments, then `value` for every joint triplet.
std::string values_line(double value, int count = 99, const std::string& sep = ",") {
  std::string s;
  for (int i = 0; i < count; ++i) s += (i ? sep : "") + std::to_string(i < 6 ? 0.0 : value);
  return s;
}

std::string h36m_text_error(const std::string& text) {
  try {
    import_h36m_text(text, "mem.txt");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

bool same_clip(const Clip& a, const Clip& b) {
  if (a.num_frames() != b.num_frames() || a.rotations.size() != b.rotations.size()) return false;
  for (size_t i = 0; i < a.rotations.size(); ++i)
    if (a.rotations[i] != b.rotations[i]) return false;
  for (int f = 0; f < a.num_frames(); ++f)
    if (a.root_translation[f] != b.root_translation[f]) return false;
  return true;
}

TEST(ImportH36m, LineParserToleratesCrlfSpacesAndOuterBlankLines) {
  const std::string plain = values_line(0.1) + "\n" + values_line(0.2) + "\n";
  const Clip ref = import_h36m_text(plain, "plain.txt");
  EXPECT_EQ(ref.num_frames(), 2);
  const std::string crlf = values_line(0.1) + "\r\n" + values_line(0.2) + "\r\n";
  const std::string spaced =
      values_line(0.1, 99, " , ") + " \n" + values_line(0.2, 99, "\t,") + "\n";
  const std::string blank_ends = "\n \r\n" + plain + "\n\n";
  for (const std::string& text : {crlf, spaced, blank_ends})
    EXPECT_TRUE(same_clip(import_h36m_text(text, "other.txt"), ref)) << text.substr(0, 40);
}

TEST(ImportH36m, LineParserNamesFileLineAndValue) {
  const std::string ok = values_line(0.1) + "\n";
  std::string e = h36m_text_error(ok + values_line(0.1, 100) + "\n");
  EXPECT_NE(e.find("mem.txt:2: expected 99 comma-separated numbers, found more"), std::string::npos)
      << e;
  std::string empty_value = values_line(0.1);
  const std::string token = std::to_string(0.1);
  empty_value.replace(empty_value.find("," + token) + 1, token.size(), "");
  e = h36m_text_error(ok + ok + empty_value + "\n");
  EXPECT_NE(e.find("mem.txt:3: value 7 is not a number: ''"), std::string::npos) << e;
  e = h36m_text_error(ok + ok + "\n" + ok);
  EXPECT_NE(e.find("mem.txt:3: blank line inside the data"), std::string::npos) << e;
  e = h36m_text_error("\n \n");
  EXPECT_NE(e.find("mem.txt"), std::string::npos) << e;
  EXPECT_NE(e.find("no data lines"), std::string::npos) << e;
}

}  // namespace
}  // namespace motron::sim
