#include "slam_plugins/scan_matcher.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

namespace slam_plugins {

using wheelchair_hw::Point2D;
using wheelchair_hw::Pose2D;

void ScanMatcher::collectPoints(const PointCloud& cloud, double min_spacing, std::size_t max_points,
                                std::vector<Point2D>& out) {
  out.clear();
  const double min_sq = min_spacing * min_spacing;
  for (const PointCloud::Group& g : cloud.groups) {
    bool first = true;
    Point2D last;
    for (const Point2D& p : g.hits) {
      if (!first && min_sq > 0.0) {
        const double dx = p.x - last.x, dy = p.y - last.y;
        if (dx * dx + dy * dy < min_sq) continue;
      }
      out.push_back(p);
      last = p;
      first = false;
    }
  }
  if (max_points > 0 && out.size() > max_points) {
    const std::size_t n = out.size();
    for (std::size_t k = 0; k < max_points; ++k) out[k] = out[k * n / max_points];
    out.resize(max_points);
  }
}

namespace {
// The Gauss-Newton sums over the points at one pose.
struct PointSums {
  double h00 = 0, h01 = 0, h02 = 0, h11 = 0, h12 = 0, h22 = 0, g0 = 0, g1 = 0, g2 = 0;
  double cost = 0, inliers = 0, wsq = 0, wsum = 0;
};

// Any loss, through its own functions.
void sumPoints(const DistanceField& field, const std::vector<Point2D>& points, const Pose2D& pose,
               const RobustLoss& loss, double inlier, PointSums& out) {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  PointSums t;
  for (const Point2D& p : points) {
    const double rx = c * p.x - s * p.y, ry = s * p.x + c * p.y;
    double gx, gy;
    const double r = field.interpolate(pose.x + rx, pose.y + ry, &gx, &gy);
    const double jt = gy * rx - gx * ry;  // d r / d θ
    const double w = loss.weight(r);
    t.cost += loss.cost(r);
    t.inliers += r < inlier ? 1.0 : 0.0;
    const double wgx = w * gx, wgy = w * gy, wjt = w * jt;
    t.h00 += wgx * gx;
    t.h01 += wgx * gy;
    t.h02 += wgx * jt;
    t.h11 += wgy * gy;
    t.h12 += wgy * jt;
    t.h22 += wjt * jt;
    t.g0 += wgx * r;
    t.g1 += wgy * r;
    t.g2 += wjt * r;
    t.wsq += w * r * r;
    t.wsum += w;
  }
  out = t;
}

// The same sums for the Cauchy loss, the hot loop of every matcher: the
// weight with one division, Σ log(1 + r²/k²) as the log of a product (one
// log per many points), and pairs of independent sums in one SSE2 register.
// Every lane does the scalar Cauchy formula's operations (w = k²/(k² + r²)
// through DistanceField::interpolate's arithmetic) in the scalar order, so
// the sums equal that formula's to the last bit (test_map_core checks it).
void sumPointsCauchy(const DistanceField& field, const std::vector<Point2D>& points, const Pose2D& pose,
                     double scale, double inlier, PointSums& out) {
  typedef double V2 __attribute__((vector_size(16)));
  typedef int I2 __attribute__((vector_size(8)));
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  const double k2 = scale * scale, inv_k2 = 1.0 / k2;
  const double inv = field.inverseResolution();
  const double max_distance = field.maxDistance();  // what interpolate() returns off the map
  const V2 rot_x = {c, s}, rot_y = {-s, c}, origin = {pose.x, pose.y};
  const V2 vinv = {inv, inv}, half = {0.5, 0.5}, one = {1.0, 1.0};
  V2 h00_h01 = {0, 0}, h02_h12 = {0, 0}, h11_h22 = {0, 0}, g0_g1 = {0, 0}, g2_wsq = {0, 0};
  double inliers = 0, wsum = 0, product = 1.0, log_sum = 0.0;
  DistanceField::TileCursor cursor;
  for (const Point2D& p : points) {
    const V2 px = {p.x, p.x}, py = {p.y, p.y};
    const V2 rxy = rot_x * px + rot_y * py;  // (c x - s y, s x + c y)
    const V2 uv = (origin + rxy) * vinv - half;
    // floor() as interpolate() does it.
    I2 ij = __builtin_convertvector(uv, I2);
    ij += __builtin_convertvector(uv < __builtin_convertvector(ij, V2), I2);
    const V2 a = uv - __builtin_convertvector(ij, V2);  // (ax, ay)
    float d00, d10, d01, d11;
    double r;
    V2 g;
    if (field.corners(ij[0], ij[1], d00, d10, d01, d11, cursor)) {
      const V2 b = one - a;  // (bx, by)
      const V2 b_swapped = {b[1], b[0]}, a_swapped = {a[1], a[0]};
      const V2 diff1 = {static_cast<double>(d10 - d00), static_cast<double>(d01 - d00)};
      const V2 diff2 = {static_cast<double>(d11 - d01), static_cast<double>(d11 - d10)};
      g = (b_swapped * diff1 + a_swapped * diff2) * vinv;
      const V2 bx = {b[0], b[0]}, ax = {a[0], a[0]};
      const V2 low = {static_cast<double>(d00), static_cast<double>(d01)};
      const V2 high = {static_cast<double>(d10), static_cast<double>(d11)};
      const V2 m = bx * low + ax * high;
      r = b[1] * m[0] + a[1] * m[1];
    } else {
      g = V2{0.0, 0.0};
      r = max_distance;
    }
    const double gx = g[0], gy = g[1];
    const double jt = gy * rxy[0] - gx * rxy[1];  // d r / d θ
    const double q = k2 + r * r;
    const double w = k2 / q;
    product *= q * inv_k2;
    if (product > 1e200) {
      log_sum += std::log(product);
      product = 1.0;
    }
    inliers += r < inlier ? 1.0 : 0.0;
    const V2 wg = V2{w, w} * g;  // (wgx, wgy)
    const double wjt = w * jt;
    h00_h01 += V2{wg[0], wg[0]} * g;
    h02_h12 += wg * V2{jt, jt};
    h11_h22 += V2{wg[1], wjt} * V2{gy, jt};
    g0_g1 += wg * V2{r, r};
    g2_wsq += V2{wjt, w * r} * V2{r, r};
    wsum += w;
  }
  out.h00 = h00_h01[0];
  out.h01 = h00_h01[1];
  out.h02 = h02_h12[0];
  out.h12 = h02_h12[1];
  out.h11 = h11_h22[0];
  out.h22 = h11_h22[1];
  out.g0 = g0_g1[0];
  out.g1 = g0_g1[1];
  out.g2 = g2_wsq[0];
  out.wsq = g2_wsq[1];
  out.cost = k2 * (log_sum + std::log(product));
  out.inliers = inliers;
  out.wsum = wsum;
}
}  // namespace

void ScanMatcher::accumulate(const DistanceField& field, const std::vector<Point2D>& points, const Pose2D& pose,
                             const Prior* prior, Normal& n) const {
  PointSums t;
  if (options_.loss.kind == RobustLoss::Kind::kCauchy) {
    sumPointsCauchy(field, points, pose, options_.loss.scale, options_.inlier_distance, t);
  } else {
    sumPoints(field, points, pose, options_.loss, options_.inlier_distance, t);
  }
  n.h << t.h00, t.h01, t.h02, t.h01, t.h11, t.h12, t.h02, t.h12, t.h22;
  n.g << t.g0, t.g1, t.g2;
  n.cost = t.cost;
  n.inliers = t.inliers;
  n.weighted_squares = t.wsq;
  n.weights = t.wsum;
  if (prior) {
    const Eigen::Vector3d e(pose.x - prior->pose.x, pose.y - prior->pose.y,
                            wheelchair_hw::normalizeAngle(pose.theta - prior->pose.theta));
    const Eigen::Vector3d oe = prior->information * e;
    n.cost += e.dot(oe);
    n.g += oe;
  }
}

double ScanMatcher::searchScore(const DistanceField& field, const std::vector<Point2D>& points, const Pose2D& pose,
                                int stride, const Prior* prior) const {
  // Geman-McClure, k² r² / (k² + r²): bounded like the matching loss, no log.
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  const double k2 = options_.loss.scale * options_.loss.scale;
  double sum = 0.0;
  for (std::size_t i = 0; i < points.size(); i += static_cast<std::size_t>(stride)) {
    const Point2D& p = points[i];
    const double r = field.interpolate(pose.x + c * p.x - s * p.y, pose.y + s * p.x + c * p.y);
    const double r2 = r * r;
    sum += k2 * r2 / (k2 + r2);
  }
  if (prior) {
    const Eigen::Vector3d e(pose.x - prior->pose.x, pose.y - prior->pose.y,
                            wheelchair_hw::normalizeAngle(pose.theta - prior->pose.theta));
    sum += e.dot(prior->information * e) / static_cast<double>(stride);
  }
  return sum;
}

void ScanMatcher::finish(const Normal& n, std::size_t points, Result& r) const {
  r.points = static_cast<int>(points);
  r.cost = n.cost;
  r.inlier_fraction = points > 0 ? n.inliers / static_cast<double>(points) : 0.0;
  r.information = n.h;
  const double a = n.h(0, 0), b = n.h(0, 1), d = n.h(1, 1);
  const double half = 0.5 * (a - d);
  r.min_translation_information = 0.5 * (a + d) - std::sqrt(half * half + b * b);
  r.covariance.setZero();
  const double det = n.h.determinant();
  if (std::isfinite(det) && det > 1e-12) {
    const double variance = n.weighted_squares / std::max(1.0, n.weights - 3.0);
    r.covariance = n.h.inverse() * variance;
  }
}

ScanMatcher::Result ScanMatcher::evaluate(const DistanceField& field, const std::vector<Point2D>& points,
                                          const Pose2D& pose) const {
  Normal n;
  accumulate(field, points, pose, nullptr, n);
  Result r;
  r.pose = pose;
  r.converged = true;
  finish(n, points.size(), r);
  return r;
}

ScanMatcher::Result ScanMatcher::match(const DistanceField& field, const std::vector<Point2D>& points,
                                       const Pose2D& initial, const Prior* prior) const {
  return match(field, points, std::vector<Pose2D>{initial}, prior);
}

ScanMatcher::Result ScanMatcher::match(const DistanceField& field, const std::vector<Point2D>& points,
                                       const std::vector<Pose2D>& starts, const Prior* prior) const {
  Result r;
  if (starts.empty()) return r;
  r.pose = starts.front();
  if (points.empty()) {
    Normal n;
    accumulate(field, points, r.pose, prior, n);
    finish(n, 0, r);
    return r;
  }
  const bool search = options_.rotation_search > 0.0 && options_.rotation_search_step > 0.0;
  const int stride = std::max(1, options_.search_stride);
  if (!search && starts.size() == 1) return refine(field, points, starts.front(), prior);
  if (options_.search_skip_score > 0.0) {
    // The first start already fits as well as a converged match usually does: no search.
    const double n = std::ceil(static_cast<double>(points.size()) / stride);
    const double k2 = options_.loss.scale * options_.loss.scale;
    if (searchScore(field, points, starts.front(), stride, nullptr) <= options_.search_skip_score * k2 * n) {
      return refine(field, points, starts.front(), prior);
    }
  }
  // The best heading around each start.
  const double fine = options_.rotation_search_step, coarse = 2.0 * fine;
  const int steps = search ? static_cast<int>(std::floor(options_.rotation_search / coarse + 1e-9)) : 0;
  struct Candidate {
    Pose2D pose;
    double score;
  };
  std::vector<Candidate> best(starts.size());
  for (std::size_t i = 0; i < starts.size(); ++i) {
    double best_score = std::numeric_limits<double>::infinity(), best_offset = 0.0;
    auto consider = [&](double offset) {
      const Pose2D candidate(starts[i].x, starts[i].y, wheelchair_hw::normalizeAngle(starts[i].theta + offset));
      const double c = searchScore(field, points, candidate, stride, prior);
      if (c < best_score) {
        best_score = c;
        best_offset = offset;
      }
    };
    // Coarse headings in the order 0, -1, +1, -2, ... (ties keep the
    // smaller turn), then the fine neighbours of the best.
    for (int j = 0; j <= 2 * steps; ++j) consider(((j % 2 == 1) ? -(j + 1) / 2 : j / 2) * coarse);
    if (steps > 0) {
      const double centre = best_offset;
      consider(centre - fine);
      consider(centre + fine);
    }
    best[i] = {Pose2D(starts[i].x, starts[i].y, wheelchair_hw::normalizeAngle(starts[i].theta + best_offset)),
               best_score};
  }
  double lowest = std::numeric_limits<double>::infinity();
  for (const Candidate& c : best) lowest = std::min(lowest, c.score);
  // Refine every start whose best heading scores near the lowest; keep the
  // lowest final cost, a later start having to beat earlier ones by start_margin.
  bool have = false;
  for (std::size_t i = 0; i < best.size(); ++i) {
    if (best[i].score > lowest * options_.refine_ratio && best[i].score != lowest) continue;
    Result m = refine(field, points, best[i].pose, prior);
    m.start = static_cast<int>(i);
    if (!have || m.cost < r.cost * (1.0 - options_.start_margin)) {
      r = m;
      have = true;
    }
  }
  return r;
}

ScanMatcher::Result ScanMatcher::refine(const DistanceField& field, const std::vector<Point2D>& points,
                                        const Pose2D& initial, const Prior* prior) const {
  Result r;
  Pose2D pose = initial;
  Normal now;
  accumulate(field, points, pose, prior, now);
  double lambda = options_.initial_damping;
  Normal next;
  for (int it = 0; it < options_.max_iterations; ++it) {
    r.iterations = it + 1;
    Eigen::Matrix3d h = now.h;
    if (prior) h += prior->information;
    for (int k = 0; k < 3; ++k) h(k, k) += lambda * std::max(h(k, k), 1e-9) + 1e-12;
    const Eigen::Vector3d step = h.ldlt().solve(-now.g);
    if (!step.allFinite()) break;
    const Pose2D candidate(pose.x + step(0), pose.y + step(1), wheelchair_hw::normalizeAngle(pose.theta + step(2)));
    accumulate(field, points, candidate, prior, next);
    const bool small = std::hypot(step(0), step(1)) < options_.translation_tolerance &&
                       std::fabs(step(2)) < options_.rotation_tolerance;
    if (next.cost <= now.cost) {
      pose = candidate;
      std::swap(now, next);
      lambda = std::max(lambda * 0.1, 1e-9);
      if (small) {
        r.converged = true;
        break;
      }
    } else {
      if (small) {
        r.converged = true;  // at a minimum to within the tolerance
        break;
      }
      lambda *= 10.0;
      if (lambda > 1e4) {
        r.converged = true;  // no step improves: a (local) minimum
        break;
      }
    }
  }
  r.pose = pose;
  // The prior is not part of the reported information (it describes the scan).
  finish(now, points.size(), r);
  return r;
}

}  // namespace slam_plugins
