#include "slam_plugins/distance_field.h"

#include <stdexcept>

namespace slam_plugins {

namespace {
constexpr int kNeighbours[8][2] = {{-1, -1}, {0, -1}, {1, -1}, {-1, 0}, {1, 0}, {-1, 1}, {0, 1}, {1, 1}};
// The same steps as offsets inside a tile's row-major cells.
constexpr int kTileSize = TileGrid<int>::kTileSize;
constexpr int kTileOffsets[8] = {-kTileSize - 1, -kTileSize, -kTileSize + 1, -1, 1, kTileSize - 1, kTileSize, kTileSize + 1};
}  // namespace

DistanceField::DistanceField(const Options& options)
    : options_(options), inv_resolution_(1.0 / options.resolution) {
  if (!(options.resolution > 0.0)) throw std::invalid_argument("DistanceField: resolution must be > 0");
  max_cells_ = static_cast<int>(std::floor(options.max_distance * inv_resolution_ + 1e-9));
  if (max_cells_ < 1 || max_cells_ > 126) {
    throw std::invalid_argument("DistanceField: max_distance must be 1 to 126 cells");
  }
  max_squared_ = max_cells_ * max_cells_;
  max_distance_ = static_cast<float>(max_cells_ * options.resolution);
  distances_.resize(static_cast<std::size_t>(max_squared_) + 1);
  for (int sq = 0; sq <= max_squared_; ++sq) {
    distances_[static_cast<std::size_t>(sq)] = static_cast<float>(std::sqrt(static_cast<double>(sq)) * options.resolution);
  }
  distance_ = TileGrid<float>(max_distance_);
}

std::size_t DistanceField::memoryBytes() const {
  std::size_t bytes = state_.memoryBytes() + distance_.memoryBytes();
  for (const auto& b : queue_.buckets) bytes += b.capacity() * sizeof(Entry);
  return bytes;
}

bool DistanceField::nearestObstacle(const CellIndex& c, CellIndex& obstacle) const {
  const State& s = state_.get(c);
  if (s.dx == kNone) return false;
  obstacle = {c.x + s.dx, c.y + s.dy};
  return true;
}

void DistanceField::push(const CellIndex& c, int priority) {
  if (queue_.buckets.empty()) queue_.buckets.resize(static_cast<std::size_t>(max_squared_) + 1);
  queue_.buckets[static_cast<std::size_t>(priority)].push_back({c, priority});
  ++queued_;
  if (priority < min_bucket_) min_bucket_ = priority;
}

void DistanceField::clearCell(const CellIndex& c, State& s) {
  s.dx = s.dy = kNone;
  if (distance_.get(c) != max_distance_) distance_.at(c) = max_distance_;
}

void DistanceField::addObstacle(const CellIndex& c) {
  if (state_.get(c).flags & kObstacleFlag) return;
  State& s = state_.at(c);
  s.flags = kObstacleFlag | kQueuedFlag;  // and no longer to be raised
  s.dx = s.dy = 0;
  distance_.at(c) = 0.0f;
  push(c, 0);
}

void DistanceField::removeObstacle(const CellIndex& c) {
  if (!(state_.get(c).flags & kObstacleFlag)) return;
  State& s = state_.at(c);
  s.flags = kRaiseFlag;
  clearCell(c, s);
  push(c, 0);
}

void DistanceField::apply(const std::vector<CellChange>& changes) {
  for (const CellChange& ch : changes) {
    if (ch.occupied) {
      addObstacle(ch.cell);
    } else {
      removeObstacle(ch.cell);
    }
  }
}

std::size_t DistanceField::update() {
  std::size_t processed = 0;
  auto& buckets = queue_.buckets;
  while (queued_ > 0) {
    while (buckets[static_cast<std::size_t>(min_bucket_)].empty()) ++min_bucket_;
    auto& bucket = buckets[static_cast<std::size_t>(min_bucket_)];
    const Entry e = bucket.back();
    bucket.pop_back();
    --queued_;
    const State s = state_.get(e.cell);
    if (s.flags & kRaiseFlag) {
      raise(e.cell);
      ++processed;
    } else if (s.dx != kNone && squared(s.dx, s.dy) == e.priority) {
      // (An entry whose cell was lowered further since is stale: skipped.)
      if (s.flags & kQueuedFlag) state_.at(e.cell).flags &= static_cast<uint8_t>(~kQueuedFlag);
      if (state_.get(e.cell.x + s.dx, e.cell.y + s.dy).flags & kObstacleFlag) {
        lower(e.cell, s);
        ++processed;
      }
    }
  }
  min_bucket_ = 0;
  return processed;
}

// The obstacle that `c` referred to is gone: every neighbour that referred to
// a vanished obstacle is cleared and raised in turn; neighbours that still
// refer to a live obstacle are queued to lower into the cleared region.
void DistanceField::raise(const CellIndex& c) {
  constexpr int kMask = TileGrid<State>::kTileMask;
  const int ix = c.x & kMask, iy = c.y & kMask;
  if (ix > 0 && iy > 0 && ix < kMask && iy < kMask) {
    // All neighbours in c's tile, which is written to anyway (c's own flag).
    const int tx = TileGrid<State>::tileOf(c.x), ty = TileGrid<State>::tileOf(c.y);
    const int centre = TileGrid<State>::indexInTile(c.x, c.y);
    State* st = state_.mutableTileData(tx, ty);
    float* dt = nullptr;
    for (int k = 0; k < 8; ++k) {
      State& sn = st[centre + kTileOffsets[k]];
      if (sn.dx == kNone || (sn.flags & kRaiseFlag)) continue;
      const int old = squared(sn.dx, sn.dy);
      const CellIndex n{c.x + kNeighbours[k][0], c.y + kNeighbours[k][1]};
      if (!(state_.get(n.x + sn.dx, n.y + sn.dy).flags & kObstacleFlag)) {
        sn.dx = sn.dy = kNone;
        const float* dro = dt ? dt : distance_.tileData(tx, ty);
        if (dro && dro[centre + kTileOffsets[k]] != max_distance_) {
          if (!dt) dt = distance_.mutableTileData(tx, ty);
          dt[centre + kTileOffsets[k]] = max_distance_;
        }
        sn.flags = static_cast<uint8_t>((sn.flags & ~kQueuedFlag) | kRaiseFlag);
        push(n, old);
      } else if (!(sn.flags & kQueuedFlag)) {
        sn.flags |= kQueuedFlag;
        push(n, old);
      }
    }
    st[centre].flags &= static_cast<uint8_t>(~kRaiseFlag);
    return;
  }
  for (const auto& d : kNeighbours) {
    const CellIndex n{c.x + d[0], c.y + d[1]};
    const State& sn = state_.get(n);
    if (sn.dx == kNone || (sn.flags & kRaiseFlag)) continue;
    const int old = squared(sn.dx, sn.dy);
    if (!(state_.get(n.x + sn.dx, n.y + sn.dy).flags & kObstacleFlag)) {
      State& w = state_.at(n);
      clearCell(n, w);
      w.flags = static_cast<uint8_t>((w.flags & ~kQueuedFlag) | kRaiseFlag);
      push(n, old);
    } else if (!(sn.flags & kQueuedFlag)) {
      state_.at(n).flags |= kQueuedFlag;
      push(n, old);
    }
  }
  State& s = state_.at(c);
  s.flags &= static_cast<uint8_t>(~kRaiseFlag);
}

// Bit k set: neighbour k of the cell at `centre` (inside its tile, not on
// the tile's border; its state s) gets nearer to s's obstacle through it:
// within max_distance, not being raised, and with no nearer obstacle yet.
unsigned DistanceField::improvable(const State* tile, int centre, const State& s) const {
#ifdef SLAM_PLUGINS_SSE2
  // The eight neighbours' states as 32-bit lanes (dx, dy, flags, spare bytes),
  // in kNeighbours order: (-33, -32, -31, -1) and (+1, +31, +32, +33).
  static_assert(sizeof(State) == 4 && kTileSize == 32, "lanes assume 4-byte states in 32-cell rows");
  const __m128 top = _mm_loadu_ps(reinterpret_cast<const float*>(tile + centre - kTileSize - 1));
  const __m128 mid = _mm_loadu_ps(reinterpret_cast<const float*>(tile + centre - 1));
  const __m128 bottom = _mm_loadu_ps(reinterpret_cast<const float*>(tile + centre + kTileSize - 2));
  const __m128 top2_mid0 = _mm_shuffle_ps(top, mid, _MM_SHUFFLE(0, 0, 2, 2));
  const __m128 mid2_bottom1 = _mm_shuffle_ps(mid, bottom, _MM_SHUFFLE(1, 1, 2, 2));
  const __m128i lanes[2] = {_mm_castps_si128(_mm_shuffle_ps(top, top2_mid0, _MM_SHUFFLE(2, 0, 1, 0))),
                            _mm_castps_si128(_mm_shuffle_ps(mid2_bottom1, bottom, _MM_SHUFFLE(3, 2, 2, 0)))};
  // (dx, dy) of c's obstacle minus each step, as 16-bit pairs: madd gives the squares' sums.
  const __m128i own = _mm_set1_epi32(static_cast<int>((static_cast<uint32_t>(static_cast<uint16_t>(s.dy)) << 16) |
                                                      static_cast<uint16_t>(s.dx)));
  const __m128i steps[2] = {_mm_setr_epi16(-1, -1, 0, -1, 1, -1, -1, 0), _mm_setr_epi16(1, 0, -1, 1, 0, 1, 1, 1)};
  const __m128i low_byte = _mm_set1_epi32(0xff), none = _mm_set1_epi32(0x80);
  const __m128i raise_bit = _mm_set1_epi32(kRaiseFlag << 16), max_sq = _mm_set1_epi32(max_squared_);
  unsigned mask = 0;
  for (int h = 0; h < 2; ++h) {
    const __m128i v = lanes[h];
    const __m128i offered = _mm_sub_epi16(own, steps[h]);
    const __m128i sq = _mm_madd_epi16(offered, offered);
    // The neighbour's own (dx, dy) as 16-bit pairs, sign-extended.
    const __m128i dx = _mm_and_si128(_mm_srai_epi16(_mm_slli_epi16(v, 8), 8), _mm_set1_epi32(0xffff));
    const __m128i dy = _mm_slli_epi32(_mm_srai_epi16(v, 8), 16);
    const __m128i own_pair = _mm_or_si128(dx, dy);
    const __m128i current = _mm_madd_epi16(own_pair, own_pair);
    const __m128i is_none = _mm_cmpeq_epi32(_mm_and_si128(v, low_byte), none);
    const __m128i nearer = _mm_or_si128(is_none, _mm_cmplt_epi32(sq, current));
    const __m128i raising = _mm_cmpeq_epi32(_mm_and_si128(v, raise_bit), raise_bit);
    const __m128i too_far = _mm_cmpgt_epi32(sq, max_sq);
    const __m128i ok = _mm_andnot_si128(_mm_or_si128(raising, too_far), nearer);
    mask |= static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(ok))) << (4 * h);
  }
  return mask;
#else
  unsigned mask = 0;
  for (int k = 0; k < 8; ++k) {
    const int dx = s.dx - kNeighbours[k][0], dy = s.dy - kNeighbours[k][1];
    const int sq = squared(dx, dy);
    const State& sn = tile[centre + kTileOffsets[k]];
    if (sq > max_squared_ || (sn.flags & kRaiseFlag)) continue;
    if (sn.dx != kNone && sq >= squared(sn.dx, sn.dy)) continue;
    mask |= 1u << k;
  }
  return mask;
#endif
}

// Offers the obstacle of `c` to its neighbours.
void DistanceField::lower(const CellIndex& c, const State& s) {
  const int ox = c.x + s.dx, oy = c.y + s.dy;
  constexpr int kMask = TileGrid<State>::kTileMask;
  const int ix = c.x & kMask, iy = c.y & kMask;
  if (ix > 0 && iy > 0 && ix < kMask && iy < kMask) {
    // All neighbours in c's tile: one lookup for the lot, and the
    // neighbour's offset to c's obstacle is c's offset minus the step.
    const int tx = TileGrid<State>::tileOf(c.x), ty = TileGrid<State>::tileOf(c.y);
    const int centre = TileGrid<State>::indexInTile(c.x, c.y);
    unsigned mask = improvable(state_.tileData(tx, ty), centre, s);
    if (!mask) return;
    State* st = state_.mutableTileData(tx, ty);
    float* dt = distance_.mutableTileData(tx, ty);
    for (; mask; mask &= mask - 1) {
      const int k = __builtin_ctz(mask);
      const int dx = s.dx - kNeighbours[k][0], dy = s.dy - kNeighbours[k][1];
      const int sq = squared(dx, dy);
      const int at = centre + kTileOffsets[k];
      State& w = st[at];
      w.dx = static_cast<int8_t>(dx);
      w.dy = static_cast<int8_t>(dy);
      w.flags |= kQueuedFlag;
      dt[at] = distances_[static_cast<std::size_t>(sq)];
      push({c.x + kNeighbours[k][0], c.y + kNeighbours[k][1]}, sq);
    }
    return;
  }
  for (const auto& d : kNeighbours) {
    const int nx = c.x + d[0], ny = c.y + d[1];
    const State& sn = state_.get(nx, ny);
    if (sn.flags & kRaiseFlag) continue;
    const int dx = ox - nx, dy = oy - ny;
    const int sq = squared(dx, dy);
    if (sq > max_squared_) continue;
    if (sn.dx != kNone && sq >= squared(sn.dx, sn.dy)) continue;
    State& w = state_.at(nx, ny);
    w.dx = static_cast<int8_t>(dx);
    w.dy = static_cast<int8_t>(dy);
    w.flags |= kQueuedFlag;
    distance_.at(nx, ny) = distances_[static_cast<std::size_t>(sq)];
    push({nx, ny}, sq);
  }
}

}  // namespace slam_plugins
