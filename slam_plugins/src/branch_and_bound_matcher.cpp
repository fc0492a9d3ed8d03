#include "slam_plugins/branch_and_bound_matcher.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace slam_plugins {

using wheelchair_hw::Point2D;
using wheelchair_hw::Pose2D;

BranchAndBoundMatcher::Grid::Grid(const LikelihoodFieldMap& map, double sigma, int levels)
    : resolution_(map.resolution()) {
  if (!(sigma > 0.0)) throw std::invalid_argument("BranchAndBoundMatcher::Grid: sigma must be > 0");
  if (levels < 0 || levels > 12) throw std::invalid_argument("BranchAndBoundMatcher::Grid: levels must be in [0, 12]");
  CellIndex lo, hi;
  level_.resize(static_cast<std::size_t>(levels) + 1);
  // Scores are (nearly) zero beyond max_distance of every wall: the field's
  // tiles bound the grid, or the occupancy's when the far score is not zero.
  const DistanceField& field = map.field();
  const double inv_two_sigma2 = 1.0 / (2.0 * sigma * sigma);
  const uint8_t far_score = static_cast<uint8_t>(
      std::lround(255.0 * std::exp(-static_cast<double>(field.maxDistance()) * field.maxDistance() * inv_two_sigma2)));
  const bool bounded = far_score == 0 ? field.distances().cellBounds(lo, hi) : map.occupancy().grid().cellBounds(lo, hi);
  if (!bounded) return;
  origin_ = lo;
  width_ = hi.x - lo.x + 1;
  height_ = hi.y - lo.y + 1;

  // Base level: the score of every cell, from a table over the distances
  // (1/16 cell steps: far finer than the 1/255 score steps need).
  Level& base = level_[0];
  base.width = width_;
  base.height = height_;
  base.cells.assign(static_cast<std::size_t>(width_) * height_, far_score);
  const TileGrid<float>& distances = field.distances();
  constexpr int kTile = TileGrid<float>::kTileSize;
  const double table_step = resolution_ / 16.0;
  std::vector<uint8_t> table(static_cast<std::size_t>(field.maxDistance() / table_step) + 2);
  for (std::size_t k = 0; k < table.size(); ++k) {
    const double d = k * table_step;
    table[k] = static_cast<uint8_t>(std::lround(255.0 * std::exp(-d * d * inv_two_sigma2)));
  }
  const double to_table = 1.0 / table_step;
  for (int ty = TileGrid<float>::tileOf(lo.y); ty <= TileGrid<float>::tileOf(hi.y); ++ty) {
    for (int tx = TileGrid<float>::tileOf(lo.x); tx <= TileGrid<float>::tileOf(hi.x); ++tx) {
      const float* t = distances.tileData(tx, ty);
      if (!t) continue;  // farther than max_distance from every obstacle
      for (int j = 0; j < kTile; ++j) {
        const int y = ty * kTile + j - lo.y;
        if (y < 0 || y >= height_) continue;
        uint8_t* row = &base.cells[static_cast<std::size_t>(y) * width_];
        for (int i = 0; i < kTile; ++i) {
          const int x = tx * kTile + i - lo.x;
          if (x < 0 || x >= width_) continue;
          const std::size_t k = static_cast<std::size_t>(t[j * kTile + i] * to_table + 0.5);
          row[x] = table[std::min(k, table.size() - 1)];
        }
      }
    }
  }

  // Level h from level h-1, separably: first along x, then along y. Level h
  // covers base coordinates [-pad_h, W) x [-pad_h, H); outside reads as 0.
  std::vector<uint8_t> tmp;
  for (int h = 1; h <= levels; ++h) {
    const int half = 1 << (h - 1);
    const Level& prev = level_[static_cast<std::size_t>(h - 1)];
    Level& l = level_[static_cast<std::size_t>(h)];
    l.pad = (1 << h) - 1;
    l.width = width_ + l.pad;
    l.height = height_ + l.pad;
    // tmp(x, y) = max(prev(x, y), prev(x + half, y)) for x in [-pad_h, W), y in [-pad_{h-1}, H).
    tmp.assign(static_cast<std::size_t>(l.width) * prev.height, 0);
    for (int y = 0; y < prev.height; ++y) {
      const uint8_t* in = &prev.cells[static_cast<std::size_t>(y) * prev.width];
      uint8_t* out = &tmp[static_cast<std::size_t>(y) * l.width];
      // prev column of base x is x + prev.pad; out column of base x is x + l.pad.
      for (int x = -l.pad; x < width_; ++x) {
        const int a = x + prev.pad, b = x + half + prev.pad;
        const uint8_t va = (a >= 0 && a < prev.width) ? in[a] : 0;
        const uint8_t vb = (b >= 0 && b < prev.width) ? in[b] : 0;
        out[x + l.pad] = std::max(va, vb);
      }
    }
    // l(x, y) = max(tmp(x, y), tmp(x, y + half)); tmp row of base y is y + prev.pad.
    l.cells.assign(static_cast<std::size_t>(l.width) * l.height, 0);
    for (int y = -l.pad; y < height_; ++y) {
      const int a = y + prev.pad, b = y + half + prev.pad;
      const uint8_t* ra = (a >= 0 && a < prev.height) ? &tmp[static_cast<std::size_t>(a) * l.width] : nullptr;
      const uint8_t* rb = (b >= 0 && b < prev.height) ? &tmp[static_cast<std::size_t>(b) * l.width] : nullptr;
      uint8_t* out = &l.cells[static_cast<std::size_t>(y + l.pad) * l.width];
      if (ra && rb) {
        for (int x = 0; x < l.width; ++x) out[x] = std::max(ra[x], rb[x]);
      } else if (ra || rb) {
        const uint8_t* r = ra ? ra : rb;
        std::copy(r, r + l.width, out);
      }
    }
  }
}

std::size_t BranchAndBoundMatcher::Grid::memoryBytes() const {
  std::size_t bytes = sizeof(*this);
  for (const Level& l : level_) bytes += sizeof(Level) + l.cells.capacity();
  return bytes;
}

int BranchAndBoundMatcher::scoreAt(const Grid& grid, int level, const Scratch& s, const Candidate& c) {
  const std::size_t first = static_cast<std::size_t>(c.angle) * s.n;
  const int* cx = &s.cx[first];
  const int* cy = &s.cy[first];
  const Grid::Level& l = grid.level_[static_cast<std::size_t>(level)];
  const uint8_t* cells = l.cells.data();
  const unsigned width = static_cast<unsigned>(l.width), height = static_cast<unsigned>(l.height);
  const int dx = c.ox + l.pad, dy = c.oy + l.pad;
  int sum = 0;
  for (std::size_t i = 0; i < s.n; ++i) {
    const unsigned x = static_cast<unsigned>(cx[i] + dx), y = static_cast<unsigned>(cy[i] + dy);
    if (x < width && y < height) sum += cells[static_cast<std::size_t>(y) * width + x];
  }
  return sum;
}

void BranchAndBoundMatcher::branch(const Grid& grid, int level, Candidate* begin, Candidate* end, int window,
                                   const Scratch& s, Candidate& best, uint64_t& evaluated) {
  for (Candidate* c = begin; c != end; ++c) {
    if (c->score <= best.score) return;  // sorted: nothing after this can win either
    if (level == 0) {
      best = *c;
      return;
    }
    const int half = 1 << (level - 1);
    std::array<Candidate, 4> children;
    int count = 0;
    for (int dy = 0; dy <= half; dy += half) {
      for (int dx = 0; dx <= half; dx += half) {
        Candidate child{c->angle, c->ox + dx, c->oy + dy, 0};
        if (child.ox > window || child.oy > window) continue;
        child.score = scoreAt(grid, level - 1, s, child);
        ++evaluated;
        if (child.score <= best.score) continue;
        // Insertion into the (at most four) children, best first.
        int k = count++;
        while (k > 0 && children[static_cast<std::size_t>(k - 1)].score < child.score) {
          children[static_cast<std::size_t>(k)] = children[static_cast<std::size_t>(k - 1)];
          --k;
        }
        children[static_cast<std::size_t>(k)] = child;
      }
    }
    branch(grid, level - 1, children.data(), children.data() + count, window, s, best, evaluated);
  }
}

double BranchAndBoundMatcher::score(const Grid& grid, const std::vector<Point2D>& points, const Pose2D& pose) {
  if (points.empty()) return 0.0;
  const double inv = 1.0 / grid.resolution();
  long sum = 0;
  for (const Point2D& p : points) {
    double wx, wy;
    pose.transformPoint(p.x, p.y, wx, wy);
    sum += grid.at(0, static_cast<int>(std::floor(wx * inv)) - grid.origin().x,
                   static_cast<int>(std::floor(wy * inv)) - grid.origin().y);
  }
  return static_cast<double>(sum) / (255.0 * static_cast<double>(points.size()));
}

BranchAndBoundMatcher::Result BranchAndBoundMatcher::match(const Grid& grid, const std::vector<Point2D>& points,
                                                           const Pose2D& initial) const {
  Result result;
  result.pose = initial;
  if (points.empty() || grid.width() == 0) return result;
  const double r = grid.resolution(), inv = 1.0 / r;

  // Angular step: the farthest point moves by about one cell.
  double step = options_.angular_step;
  if (!(step > 0.0)) {
    double reach = 0.0;
    for (const Point2D& p : points) {
      const double d = std::hypot(p.x, p.y);
      if (options_.step_range <= 0.0 || d <= options_.step_range) reach = std::max(reach, d);
    }
    step = reach > r ? std::acos(1.0 - r * r / (2.0 * reach * reach)) : options_.min_angular_step;
    step = std::max(step, options_.min_angular_step);
  }
  const int angles = static_cast<int>(std::ceil(options_.angular_window / step));
  const int window = static_cast<int>(std::ceil(options_.linear_window * inv));

  // The scan rotated by every angle, in cells relative to the grid origin,
  // before any translation offset.
  Scratch s;
  s.n = points.size();
  const std::size_t scans = static_cast<std::size_t>(2 * angles + 1);
  s.cx.resize(scans * s.n);
  s.cy.resize(scans * s.n);
  for (int k = -angles; k <= angles; ++k) {
    const double theta = initial.theta + k * step;
    const double c = std::cos(theta), sn = std::sin(theta);
    const std::size_t first = static_cast<std::size_t>(k + angles) * s.n;
    for (std::size_t i = 0; i < s.n; ++i) {
      const Point2D& p = points[i];
      const double wx = initial.x + c * p.x - sn * p.y, wy = initial.y + sn * p.x + c * p.y;
      s.cx[first + i] = static_cast<int>(std::floor(wx * inv)) - grid.origin().x;
      s.cy[first + i] = static_cast<int>(std::floor(wy * inv)) - grid.origin().y;
    }
  }

  // The coarsest level whose blocks still split the window.
  int top = 0;
  while (top < grid.levels() && (1 << top) < 2 * window + 1) ++top;
  const int block = 1 << top;
  std::vector<Candidate> roots;
  for (int k = 0; k < static_cast<int>(scans); ++k) {
    for (int oy = -window; oy <= window; oy += block) {
      for (int ox = -window; ox <= window; ox += block) {
        Candidate c{k, ox, oy, 0};
        c.score = scoreAt(grid, top, s, c);
        roots.push_back(c);
      }
    }
  }
  result.evaluated = roots.size();
  std::sort(roots.begin(), roots.end(), [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  Candidate best;
  // Candidates must reach min_score: a sum of at least min_score · 255 · n.
  best.score = static_cast<int>(std::ceil(options_.min_score * 255.0 * static_cast<double>(s.n))) - 1;
  best.angle = -1;
  // The window's centre (the initial guess) is a lattice pose: when it
  // already scores well it bounds the search from the start, which prunes
  // far more (and changes nothing else: only a strictly better pose replaces it).
  Candidate centre{angles, 0, 0, 0};
  centre.score = scoreAt(grid, 0, s, centre);
  ++result.evaluated;
  if (centre.score > best.score) best = centre;
  branch(grid, top, roots.data(), roots.data() + roots.size(), window, s, best, result.evaluated);
  if (best.angle < 0) return result;
  result.found = true;
  result.score = best.score / (255.0 * static_cast<double>(s.n));
  result.pose = Pose2D(initial.x + best.ox * r, initial.y + best.oy * r,
                       wheelchair_hw::normalizeAngle(initial.theta + (best.angle - angles) * step));
  return result;
}

}  // namespace slam_plugins
