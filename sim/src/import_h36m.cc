// Human3.6M exponential-map import, spec section 9. See docs/mocap_import.md for the levelling
// decisions.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "motron/error.h"
#include "motron/kinematics.h"
#include "motron/sim/file_reader.h"
#include "motron/sim/mocap_import.h"

namespace motron::sim {

namespace {

constexpr int kValuesPerLine = 99;
constexpr double kH36mFps = 50.0;
constexpr double kMm = 1e-3;

// Foot joints of h36m_skeleton(): ankles, toe bases and toe tips ("Site").
const int kFootJoints[] = {3, 4, 5, 8, 9, 10};
// The points that touch the floor when a foot is flat: toe bases and toe tips.
const int kToeJoints[] = {4, 5, 9, 10};

// A plane fit is trusted only if the points spread this far (m, std) in both in-plane
// directions and the plane is tilted by less than this from the source's +y.
constexpr double kMinSpreadFoot = 0.15;
constexpr double kMinSpreadToes = 0.05;
constexpr double kMaxTiltDeg = 45.0;
// The toe-point plane of a near-static clip is trusted only if this flat (m, rms) and within
// this angle of the body's mean up direction.
constexpr double kMaxToeRms = 0.015;
constexpr double kMaxToeVsBodyDeg = 25.0;

// Parses the 99 comma-separated numbers of one line. Returns false at a blank line.
bool parse_line(const char* begin, const char* end, long line, const std::string& path,
                double* out) {
  const char* p = begin;
  while (p < end && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
  if (p == end) return false;
  int n = 0;
  std::string buf;
  while (true) {
    const char* q = p;
    while (q < end && *q != ',') ++q;
    if (n >= kValuesPerLine)
      throw file_error(
          path, line,
          "expected " + std::to_string(kValuesPerLine) + " comma-separated numbers, found more");
    buf.assign(p, q);
    char* stop = nullptr;
    errno = 0;
    const double v = std::strtod(buf.c_str(), &stop);
    while (*stop == ' ' || *stop == '\t' || *stop == '\r') ++stop;
    if (stop == buf.c_str() || *stop != '\0')
      throw file_error(path, line,
                       "value " + std::to_string(n + 1) + " is not a number: '" + buf + "'");
    if (!std::isfinite(v))
      throw file_error(path, line,
                       "value " + std::to_string(n + 1) + " is not finite: '" + buf + "'");
    out[n++] = v;
    if (q == end) break;
    p = q + 1;
  }
  if (n != kValuesPerLine)
    throw file_error(path, line,
                     "expected " + std::to_string(kValuesPerLine) +
                         " comma-separated numbers, found " + std::to_string(n));
  return true;
}

struct PlaneFit {
  bool ok = false;
  Vec3d normal = Vec3d::UnitY();
  double rms = 0.0;
};

// Least-squares plane through points; normal oriented towards +y (source up). `ok` says whether
// the fit is well-conditioned (spread in both in-plane directions, modest tilt).
PlaneFit fit_plane(const std::vector<Vec3d>& pts, double min_spread) {
  PlaneFit fit;
  if (pts.size() < 3) return fit;
  Vec3d mean = Vec3d::Zero();
  for (const Vec3d& p : pts) mean += p;
  mean /= double(pts.size());
  Mat3d cov = Mat3d::Zero();
  for (const Vec3d& p : pts) cov += (p - mean) * (p - mean).transpose();
  cov /= double(pts.size());
  Eigen::SelfAdjointEigenSolver<Mat3d> es(cov);  // ascending eigenvalues
  fit.normal = es.eigenvectors().col(0);
  if (fit.normal.y() < 0) fit.normal = -fit.normal;
  fit.rms = std::sqrt(std::max(0.0, es.eigenvalues()[0]));
  const double tilt = std::acos(std::min(1.0, fit.normal.y())) * 180.0 / M_PI;
  fit.ok = std::sqrt(std::max(0.0, es.eigenvalues()[1])) >= min_spread && tilt < kMaxTiltDeg &&
           fit.normal.allFinite();
  return fit;
}

// The rotation with the smallest angle taking unit vector a onto unit vector b.
Quatd rotation_between(const Vec3d& a, const Vec3d& b) {
  const Vec3d axis = a.cross(b);
  const double s = axis.norm(), c = a.dot(b);
  if (s < 1e-12)
    return c > 0 ? quat_identity<double>() : quat_axis_angle<double>(Vec3d::UnitX(), M_PI);
  return quat_axis_angle<double>(axis / s, std::atan2(s, c));
}

// ---------------------------------------------------------------- stages of import_h36m_text

// 1. Every data line's 99 values, frame after frame. Blank lines may lead or trail, not
// interrupt: a gap would silently join two takes.
std::vector<double> parse_values(const std::string& text, const std::string& path) {
  std::vector<double> values;
  values.reserve(text.size() / 9);
  double row[kValuesPerLine];
  long line = 0;
  size_t pos = 0;
  long last_data_line = 0;
  while (pos < text.size()) {
    size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) nl = text.size();
    ++line;
    if (parse_line(text.data() + pos, text.data() + nl, line, path, row)) {
      if (last_data_line != line - 1 && last_data_line > 0)
        throw file_error(path, line - 1, "blank line inside the data");
      values.insert(values.end(), row, row + kValuesPerLine);
      last_data_line = line;
    }
    pos = nl + 1;
  }
  return values;
}

// 2. Integrate the root increments (spec 9), in the source frame, metres; the other joints'
// exponential maps become their local rotations.
void integrate_root(const std::vector<double>& values, Clip& clip) {
  const int J = clip.num_joints();  // 32
  Quatd Q = quat_identity<double>();
  Vec3d T = Vec3d::Zero();
  for (int f = 0; f < clip.num_frames(); ++f) {
    const double* v = &values[size_t(f) * kValuesPerLine];
    if (f > 0) {
      T += quat_rotate<double>(Q, Vec3d(Vec3d(v[0], v[1], v[2]) * kMm));
      Q = quat_normalized<double>(quat_mul(Q, quat_exp<double>(-Vec3d(v[3], v[4], v[5]))));
    }
    clip.root_translation[f] = T;
    clip.rotation(f, 0) = Q;
    for (int j = 1; j < J; ++j) {
      const double* r = v + 3 * (j + 1);
      clip.rotation(f, j) = quat_exp<double>(-Vec3d(r[0], r[1], r[2]));
    }
  }
}

using FramePositions = std::vector<std::vector<Vec3d>>;  // [frame][joint], source frame

// 3a. The plane through each frame's lowest foot point. Which point is lowest depends on the
// normal, so the fit is repeated three times, starting from the source's +y.
PlaneFit fit_foot_plane(const FramePositions& pos_src) {
  const int frames = static_cast<int>(pos_src.size());
  Vec3d up = Vec3d::UnitY();
  PlaneFit fit;
  std::vector<Vec3d> lowest(frames);
  for (int iter = 0; iter < 3; ++iter) {
    for (int f = 0; f < frames; ++f) {
      int best = kFootJoints[0];
      for (int j : kFootJoints)
        if (pos_src[f][j].dot(up) < pos_src[f][best].dot(up)) best = j;
      lowest[f] = pos_src[f][best];
    }
    fit = fit_plane(lowest, kMinSpreadFoot);
    if (!fit.ok) break;
    up = fit.normal;
  }
  return fit;
}

// 3b. Near-static clip. The body's mean up direction (hips to neck) is a robust but approximate
// prior; the plane of all toe points refines it when that plane is flat, well spread and agrees
// with the prior.
PlaneFit fit_near_static(const FramePositions& pos_src, H36mLevelling& info) {
  const int frames = static_cast<int>(pos_src.size());
  Vec3d body_up = Vec3d::Zero();
  for (int f = 0; f < frames; ++f) body_up += pos_src[f][13] - pos_src[f][0];
  body_up.normalize();
  std::vector<Vec3d> toes;
  for (int f = 0; f < frames; ++f)
    for (int j : kToeJoints) toes.push_back(pos_src[f][j]);
  PlaneFit fit = fit_plane(toes, kMinSpreadToes);
  if (fit.ok && fit.rms < kMaxToeRms &&
      std::acos(std::min(1.0, fit.normal.dot(body_up))) < kMaxToeVsBodyDeg * M_PI / 180) {
    info.method = H36mLevelling::Method::kToePoints;
  } else {
    info.method = H36mLevelling::Method::kBodyUp;
    fit.ok = body_up.allFinite();
    fit.normal = fit.ok ? body_up : Vec3d::UnitY();
    fit.rms = 0;
  }
  return fit;
}

// 3. The floor normal in the source frame, from the most reliable evidence the clip has: the
// feet's plane, else the plane of the root's path (a walking subject), else 3b
// (docs/mocap_import.md).
H36mLevelling find_floor(const Clip& clip, const FramePositions& pos_src) {
  H36mLevelling info;
  PlaneFit fit = fit_foot_plane(pos_src);
  if (fit.ok) {
    info.method = H36mLevelling::Method::kFootPlane;
  } else {
    std::vector<Vec3d> path_pts(clip.root_translation.begin(), clip.root_translation.end());
    fit = fit_plane(path_pts, kMinSpreadFoot);
    if (fit.ok)
      info.method = H36mLevelling::Method::kRootPath;
    else
      fit = fit_near_static(pos_src, info);
  }
  const Vec3d up = fit.ok ? fit.normal : Vec3d::UnitY();
  info.floor_normal = up;
  info.fit_rms = fit.ok ? fit.rms : 0.0;
  info.tilt_deg = std::acos(std::min(1.0, up.y())) * 180.0 / M_PI;
  return info;
}

// 4. One constant rotation L: source -> Z-up world with the floor normal onto +z. Returns L.
Mat3d level(const Vec3d& up, Clip& clip) {
  const Mat3d A = y_up_to_z_up();
  const Quatd qL = quat_normalized<double>(
      quat_mul(rotation_between(A * up, Vec3d::UnitZ()), quat_from_matrix(A)));
  const Mat3d L = quat_to_matrix(qL);
  for (int f = 0; f < clip.num_frames(); ++f) {
    clip.root_translation[f] = L * clip.root_translation[f];
    clip.rotation(f, 0) = quat_normalized<double>(quat_mul(qL, clip.rotation(f, 0)));
  }
  return L;
}

// 5. The floor's height after L: the median over frames of the lowest foot point's height, so
// that a few frames with both feet off the floor do not move it.
double floor_height(const FramePositions& pos_src, const Mat3d& L) {
  const int frames = static_cast<int>(pos_src.size());
  std::vector<double> lows(frames);
  for (int f = 0; f < frames; ++f) {
    double low = 1e300;
    for (int j : kFootJoints) low = std::min(low, (L * pos_src[f][j]).z());
    lows[f] = low;
  }
  std::nth_element(lows.begin(), lows.begin() + frames / 2, lows.end());
  return lows[frames / 2];
}

}  // namespace

const char* to_string(H36mLevelling::Method m) {
  switch (m) {
    case H36mLevelling::Method::kFootPlane:
      return "foot-plane";
    case H36mLevelling::Method::kRootPath:
      return "root-path";
    case H36mLevelling::Method::kToePoints:
      return "toe-points";
    case H36mLevelling::Method::kBodyUp:
      return "body-up";
  }
  return "?";
}

Clip import_h36m_text(const std::string& text, const std::string& path, H36mLevelling* levelling) {
  const std::vector<double> values = parse_values(text, path);
  const int frames = static_cast<int>(values.size() / kValuesPerLine);
  if (frames == 0) throw file_error(path, 0, "no data lines");

  Clip clip;
  clip.skeleton = h36m_skeleton();
  clip.fps = kH36mFps;
  clip.source = path;
  clip.resize(frames);
  integrate_root(values, clip);

  FramePositions pos_src(frames);
  for (int f = 0; f < frames; ++f) pos_src[f] = clip_frame_positions(clip, f);
  const H36mLevelling info = find_floor(clip, pos_src);
  const Mat3d L = level(info.floor_normal, clip);
  const double floor_z = floor_height(pos_src, L);
  for (Vec3d& t : clip.root_translation) t.z() -= floor_z;

  clip.enforce_sign_continuity();
  clip.validate();
  if (levelling) *levelling = info;
  return clip;
}

Clip import_h36m(const std::string& path, H36mLevelling* levelling) {
  return import_h36m_text(read_file_contents(path), path, levelling);
}

}  // namespace motron::sim
