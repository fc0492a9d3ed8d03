#include "slam_plugins/scan_matcher.h"

#include "slam_plugins/distance_field.h"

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

typedef double V2 __attribute__((vector_size(16)));
typedef DistanceField::Corners F4;

// Helpers of the packed loop below, in SSE2 where GCC's generic vector code
// would take the floats apart one by one.
// The first or the last two floats of f, as doubles.
inline V2 lowPair(F4 f) {
#ifdef SLAM_PLUGINS_SSE2
  return reinterpret_cast<V2>(_mm_cvtps_pd(reinterpret_cast<__m128>(f)));
#else
  return V2{f[0], f[1]};
#endif
}
inline V2 highPair(F4 f) {
#ifdef SLAM_PLUGINS_SSE2
  const __m128 m = reinterpret_cast<__m128>(f);
  return reinterpret_cast<V2>(_mm_cvtps_pd(_mm_movehl_ps(m, m)));
#else
  return V2{f[2], f[3]};
#endif
}
// Of corners (d00, d10, d01, d11): (d10 - d00, d01 - d00, d11 - d01, d11 - d10).
inline F4 cornerDifferences(F4 c) {
#ifdef SLAM_PLUGINS_SSE2
  const __m128 m = reinterpret_cast<__m128>(c);
  return reinterpret_cast<F4>(
      _mm_sub_ps(_mm_shuffle_ps(m, m, _MM_SHUFFLE(3, 3, 2, 1)), _mm_shuffle_ps(m, m, _MM_SHUFFLE(1, 2, 0, 0))));
#else
  return F4{c[1], c[2], c[3], c[3]} - F4{c[0], c[0], c[2], c[1]};
#endif
}
// (a0, b0, a1, b1) and (a2, b2, a3, b3).
inline F4 interleaveLow(F4 a, F4 b) {
#ifdef SLAM_PLUGINS_SSE2
  return reinterpret_cast<F4>(_mm_unpacklo_ps(reinterpret_cast<__m128>(a), reinterpret_cast<__m128>(b)));
#else
  return F4{a[0], b[0], a[1], b[1]};
#endif
}
inline F4 interleaveHigh(F4 a, F4 b) {
#ifdef SLAM_PLUGINS_SSE2
  return reinterpret_cast<F4>(_mm_unpackhi_ps(reinterpret_cast<__m128>(a), reinterpret_cast<__m128>(b)));
#else
  return F4{a[2], b[2], a[3], b[3]};
#endif
}

// The same sums for the Cauchy loss, the hot loop of every matcher: two
// points at a time, one in each lane of an SSE2 register (one division for
// both weights), Σ log(1 + r²/k²) as the log of a product (one log per many
// points). Every lane does the scalar Cauchy formula's operations (w = k²/(k²
// + r²) through DistanceField::interpolate's arithmetic), and each sum adds
// the first point's term and then the second's, so the sums equal that
// formula's to the last bit (test_map_core checks it).
void sumPointsCauchy(const DistanceField& field, const std::vector<Point2D>& points, const Pose2D& pose,
                     double scale, double inlier, PointSums& out) {
  typedef long long L2 __attribute__((vector_size(16)));
  typedef int I2 __attribute__((vector_size(8)));
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  const double k2 = scale * scale, inv_k2 = 1.0 / k2;
  const double inv = field.inverseResolution();
  const double max_distance = field.maxDistance();  // what interpolate() returns off the map
  const V2 vc = {c, c}, vs = {s, s}, ox = {pose.x, pose.x}, oy = {pose.y, pose.y};
  const V2 vinv = {inv, inv}, half = {0.5, 0.5}, one = {1.0, 1.0}, vk2 = {k2, k2}, vinv_k2 = {inv_k2, inv_k2};
  const V2 vinlier = {inlier, inlier};
  V2 h00_h01 = {0, 0}, h02_h12 = {0, 0}, h11_h22 = {0, 0}, g0_g1 = {0, 0}, g2_wsq = {0, 0}, inliers = {0, 0};
  double wsum = 0, product = 1.0, log_sum = 0.0;
  DistanceField::TileCursor cursor;
  const std::size_t n = points.size();
  for (std::size_t k = 0; k < n; k += 2) {
    // An odd last point fills both lanes; only its first lane is summed.
    const bool pair = k + 1 < n;
    const Point2D& p0 = points[k];
    const Point2D& p1 = points[pair ? k + 1 : k];
    const V2 px = {p0.x, p1.x}, py = {p0.y, p1.y};
    const V2 rx = vc * px - vs * py, ry = vs * px + vc * py;
    const V2 u = (ox + rx) * vinv - half, v = (oy + ry) * vinv - half;
    // floor() as interpolate() does it.
    I2 iu = __builtin_convertvector(u, I2), iv = __builtin_convertvector(v, I2);
    iu += __builtin_convertvector(u < __builtin_convertvector(iu, V2), I2);
    iv += __builtin_convertvector(v < __builtin_convertvector(iv, V2), I2);
    const V2 ax = u - __builtin_convertvector(iu, V2), ay = v - __builtin_convertvector(iv, V2);
    // Each point's corners (d00, d10, d01, d11) and their differences
    // (d10 - d00, d01 - d00, d11 - d01, d11 - d10) in float, as interpolate()
    // takes them, then each quantity of the two points in one register.
    F4 ca, cb;
    const bool on0 = field.corners(iu[0], iv[0], ca, cursor);
    if (!on0) ca = F4{0.0f, 0.0f, 0.0f, 0.0f};
    const bool on1 = field.corners(iu[1], iv[1], cb, cursor);
    if (!on1) cb = F4{0.0f, 0.0f, 0.0f, 0.0f};
    const F4 ea = cornerDifferences(ca), eb = cornerDifferences(cb);
    const F4 c_lo = interleaveLow(ca, cb), c_hi = interleaveHigh(ca, cb);
    const F4 e_lo = interleaveLow(ea, eb), e_hi = interleaveHigh(ea, eb);
    const V2 d00 = lowPair(c_lo), d10 = highPair(c_lo), d01 = lowPair(c_hi), d11 = highPair(c_hi);
    const V2 e10_00 = lowPair(e_lo), e01_00 = highPair(e_lo), e11_01 = lowPair(e_hi), e11_10 = highPair(e_hi);
    const V2 bx = one - ax, by = one - ay;
    V2 gx = (by * e10_00 + ay * e11_01) * vinv;
    V2 gy = (bx * e01_00 + ax * e11_10) * vinv;
    V2 r = by * (bx * d00 + ax * d10) + ay * (bx * d01 + ax * d11);
    if (__builtin_expect(!(on0 && on1), 0)) {
      // Off the map: the distance is max_distance and the gradient zero.
      if (!on0) r[0] = max_distance, gx[0] = 0.0, gy[0] = 0.0;
      if (!on1) r[1] = max_distance, gx[1] = 0.0, gy[1] = 0.0;
    }
    const V2 jt = gy * rx - gx * ry;  // d r / d θ
    const V2 q = vk2 + r * r;
    const V2 w = vk2 / q;
    const V2 f = q * vinv_k2;
    const V2 wgx = w * gx, wgy = w * gy, wjt = w * jt, wr = w * r;
    const V2 t00 = wgx * gx, t01 = wgx * gy, t02 = wgx * jt, t11 = wgy * gy, t12 = wgy * jt, t22 = wjt * jt;
    const V2 tg0 = wgx * r, tg1 = wgy * r, tg2 = wjt * r, tsq = wr * r;
    const V2 counted = (V2)((L2)one & (L2)(r < vinlier));
    // Lane l's terms onto the sums, the first point's before the second's.
    auto add = [&](int l) {
      product *= f[l];
      if (product > 1e200) {
        log_sum += std::log(product);
        product = 1.0;
      }
      h00_h01 += V2{t00[l], t01[l]};
      h02_h12 += V2{t02[l], t12[l]};
      h11_h22 += V2{t11[l], t22[l]};
      g0_g1 += V2{tg0[l], tg1[l]};
      g2_wsq += V2{tg2[l], tsq[l]};
      wsum += w[l];
    };
    add(0);
    if (!pair) {
      inliers[0] += counted[0];
      break;
    }
    inliers += counted;
    add(1);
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
  out.inliers = inliers[0] + inliers[1];  // counts: exact in any order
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
