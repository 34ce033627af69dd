#include "slat/eval/trajectory.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>

namespace slat::eval {

namespace {

double angle_difference(double a, double b) { return std::remainder(a - b, 2.0 * M_PI); }

Eigen::Isometry2d isometry(const StampedPose& p) {
  Eigen::Isometry2d out = Eigen::Isometry2d::Identity();
  out.translation() << p.x_mm, p.y_mm;
  out.linear() = Eigen::Rotation2Dd(p.theta_rad).toRotationMatrix();
  return out;
}

double yaw_of(const Eigen::Matrix3d& r) { return std::atan2(r(1, 0), r(0, 0)); }

/// The rigid transform that maps `from` onto `to` best (Umeyama, no scale).
Eigen::Isometry3d fit_rigid(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to,
                            Alignment alignment) {
  const auto n = static_cast<Eigen::Index>(from.size());
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  if (alignment == Alignment::se2) {
    Eigen::Matrix2Xd a(2, n), b(2, n);
    for (Eigen::Index i = 0; i < n; ++i) {
      a.col(i) = from[static_cast<std::size_t>(i)].head<2>();
      b.col(i) = to[static_cast<std::size_t>(i)].head<2>();
    }
    const Eigen::Matrix3d t = Eigen::umeyama(a, b, false);
    out.linear().topLeftCorner<2, 2>() = t.topLeftCorner<2, 2>();
    out.translation().head<2>() = t.topRightCorner<2, 1>();
  } else {
    Eigen::Matrix3Xd a(3, n), b(3, n);
    for (Eigen::Index i = 0; i < n; ++i) {
      a.col(i) = from[static_cast<std::size_t>(i)];
      b.col(i) = to[static_cast<std::size_t>(i)];
    }
    out.matrix() = Eigen::umeyama(a, b, false);
    // Planar data (z = 0 everywhere): Umeyama's sign correction may fall on
    // the zero singular value and return an in-plane reflection turned over
    // in z. The plane's own rigid fit is the answer then.
    if (out.linear().topLeftCorner<2, 2>().determinant() < 0) return fit_rigid(from, to, Alignment::se2);
  }
  return out;
}

}  // namespace

Trajectory parse_tum(std::string_view text, std::string_view source) {
  Trajectory out;
  std::istringstream in{std::string(text)};
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    double v[8];
    for (double& x : v) {
      if (!(fields >> x)) {
        throw std::runtime_error(std::string(source) + ":" + std::to_string(number) +
                                 ": expected 8 numbers (t x y z qx qy qz qw)");
      }
    }
    const double t = v[0], qx = v[4], qy = v[5], qz = v[6], qw = v[7];
    if (!std::isfinite(t) || std::abs(qx * qx + qy * qy + qz * qz + qw * qw - 1.0) > 1e-3) {
      throw std::runtime_error(std::string(source) + ":" + std::to_string(number) +
                               ": bad stamp or a quaternion that is not of unit length");
    }
    if (!out.empty() && t < out.back().t_s) {
      throw std::runtime_error(std::string(source) + ":" + std::to_string(number) + ": stamps go backwards");
    }
    const Eigen::Quaterniond q(qw, qx, qy, qz);
    out.push_back({t, v[1] * 1e3, v[2] * 1e3, yaw_of(q.toRotationMatrix())});
  }
  return out;
}

Trajectory read_tum(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot read");
  std::stringstream text;
  text << in.rdbuf();
  return parse_tum(text.str(), file.string());
}

std::vector<std::pair<std::size_t, std::size_t>> associate(const Trajectory& truth, const Trajectory& estimate,
                                                           double max_difference_s) {
  struct Candidate {
    double difference;
    std::size_t truth, estimate;
  };
  std::vector<Candidate> candidates;
  for (std::size_t e = 0; e < estimate.size(); ++e) {
    const double t = estimate[e].t_s;
    auto it = std::lower_bound(truth.begin(), truth.end(), t - max_difference_s,
                               [](const StampedPose& p, double s) { return p.t_s < s; });
    for (; it != truth.end() && it->t_s <= t + max_difference_s; ++it) {
      candidates.push_back({std::abs(it->t_s - t), static_cast<std::size_t>(it - truth.begin()), e});
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.difference < b.difference; });
  std::vector<bool> truth_used(truth.size()), estimate_used(estimate.size());
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (const auto& c : candidates) {
    if (truth_used[c.truth] || estimate_used[c.estimate]) continue;
    truth_used[c.truth] = estimate_used[c.estimate] = true;
    pairs.emplace_back(c.truth, c.estimate);
  }
  std::sort(pairs.begin(), pairs.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
  return pairs;
}

Alignment parse_alignment(std::string_view name) {
  if (name == "none") return Alignment::none;
  if (name == "se2") return Alignment::se2;
  if (name == "se3") return Alignment::se3;
  throw std::invalid_argument("alignment must be none, se2 or se3, not '" + std::string(name) + "'");
}

ErrorStats error_stats(std::vector<double> errors) {
  ErrorStats s;
  s.count = errors.size();
  if (errors.empty()) return s;
  double sum = 0, sum_sq = 0;
  for (const double e : errors) {
    sum += e;
    sum_sq += e * e;
    s.max = std::max(s.max, e);
  }
  const auto n = static_cast<double>(errors.size());
  s.mean = sum / n;
  s.rmse = std::sqrt(sum_sq / n);
  std::sort(errors.begin(), errors.end());
  const std::size_t mid = errors.size() / 2;
  s.median = errors.size() % 2 == 1 ? errors[mid] : 0.5 * (errors[mid - 1] + errors[mid]);
  return s;
}

AteResult ate(const Trajectory& truth, const Trajectory& estimate, Alignment alignment, double max_difference_s) {
  const auto pairs = associate(truth, estimate, max_difference_s);
  if (pairs.size() < 2) {
    throw std::invalid_argument("ATE: " + std::to_string(pairs.size()) + " pose pairs within " +
                                std::to_string(max_difference_s) + " s of each other (at least 2 needed)");
  }
  std::vector<Eigen::Vector3d> from, to;
  for (const auto& [q, p] : pairs) {
    from.emplace_back(estimate[p].x_mm, estimate[p].y_mm, 0.0);
    to.emplace_back(truth[q].x_mm, truth[q].y_mm, 0.0);
  }
  AteResult out;
  if (alignment != Alignment::none) out.alignment = fit_rigid(from, to, alignment);
  const double turn = yaw_of(out.alignment.linear());
  std::vector<double> position, heading;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    position.push_back((out.alignment * from[i] - to[i]).norm());
    heading.push_back(std::abs(angle_difference(estimate[pairs[i].second].theta_rad + turn,
                                                truth[pairs[i].first].theta_rad)));
  }
  out.position_mm = error_stats(std::move(position));
  out.heading_rad = error_stats(std::move(heading));
  return out;
}

RpeResult rpe(const Trajectory& truth, const Trajectory& estimate, double delta_s, double max_difference_s) {
  const auto pairs = associate(truth, estimate, max_difference_s);
  std::vector<double> translation, rotation;
  std::size_t j = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const double target = estimate[pairs[i].second].t_s + delta_s;
    j = std::max(j, i + 1);
    while (j + 1 < pairs.size() && std::abs(estimate[pairs[j + 1].second].t_s - target) <=
                                       std::abs(estimate[pairs[j].second].t_s - target)) {
      ++j;
    }
    if (j >= pairs.size()) break;
    // Only pairs whose spacing is delta within the association tolerance.
    if (std::abs(estimate[pairs[j].second].t_s - target) > max_difference_s) continue;
    const auto q = isometry(truth[pairs[i].first]).inverse() * isometry(truth[pairs[j].first]);
    const auto p = isometry(estimate[pairs[i].second]).inverse() * isometry(estimate[pairs[j].second]);
    const Eigen::Isometry2d e = q.inverse() * p;
    translation.push_back(e.translation().norm());
    rotation.push_back(std::abs(Eigen::Rotation2Dd(e.linear()).smallestAngle()));
  }
  if (translation.empty()) {
    throw std::invalid_argument("RPE: no pose pairs " + std::to_string(delta_s) + " s apart");
  }
  return {error_stats(std::move(translation)), error_stats(std::move(rotation))};
}

std::optional<StampedPose> pose_at(const Trajectory& trajectory, double t_s, double max_gap_s) {
  auto it = std::lower_bound(trajectory.begin(), trajectory.end(), t_s,
                             [](const StampedPose& p, double s) { return p.t_s < s; });
  if (it == trajectory.end()) return std::nullopt;
  if (it->t_s == t_s) return *it;
  if (it == trajectory.begin()) return std::nullopt;
  const auto& b = *it;
  const auto& a = *(it - 1);
  if (b.t_s - a.t_s > max_gap_s) return std::nullopt;
  const double f = (t_s - a.t_s) / (b.t_s - a.t_s);
  return StampedPose{t_s, a.x_mm + f * (b.x_mm - a.x_mm), a.y_mm + f * (b.y_mm - a.y_mm),
                     std::remainder(a.theta_rad + f * angle_difference(b.theta_rad, a.theta_rad), 2.0 * M_PI)};
}

}  // namespace slat::eval
