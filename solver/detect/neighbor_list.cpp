// SPDX-License-Identifier: MIT
#include "detect/neighbor_list.hpp"

#include <algorithm>
#include <cmath>

namespace bpm {

namespace {
/// Balls below which the list's loops run on one thread, as the simulation's loops do below two blocks:
/// on fewer, opening a parallel region costs more than it saves.
constexpr std::int64_t kParallelItems = 2048;
}  // namespace

double cells_along(double length, double h) {
  const double c = std::floor(length / h) + 1.0;
  return std::isfinite(c) ? c : 1.0;
}

double grid_edge(const Vec3& extent, double h, std::size_t points) {
  const double cap = 8.0 * static_cast<double>(points) + 64.0;
  while (cells_along(extent.x(), h) * cells_along(extent.y(), h) * cells_along(extent.z(), h) > cap) h *= 1.5;
  return h;
}

bool NeighborList::needs_rebuild(const Balls& balls) const {
  if (force_rebuild || x_ref.size() != balls.size()) return true;
  const double half = 0.5 * skin;
  const std::int64_t n = static_cast<std::int64_t>(balls.size());
  int moved = 0;
#pragma omp parallel for schedule(static) reduction(max : moved) if (n > kParallelItems)
  for (std::int64_t i = 0; i < n; ++i) {
    const double grow = std::max(0.0, balls.R[i] - R_ref[i]);
    const double d2 = (balls.x[i] - x_ref[i]).squaredNorm();
    if (d2 > (half - grow) * (half - grow) || grow > half) moved = 1;
  }
  return moved != 0;
}

void NeighborList::rebuild(const Balls& balls, std::vector<Pair>& pairs,
                           const std::vector<ParallelBond>& bonds, std::vector<Index>* fresh_pairs) {
  const std::int64_t n = static_cast<std::int64_t>(balls.size());
  std::vector<Pair> fresh;
  if (n > 0) {
    // Cell grid over the bounding box; cell edge >= largest cutoff 2 R_max + skin.
    Vec3 lo = balls.x[0], hi = balls.x[0];
    double rmax = 0.0;
    for (std::int64_t i = 0; i < n; ++i) {
      lo = lo.cwiseMin(balls.x[i]);
      hi = hi.cwiseMax(balls.x[i]);
      rmax = std::max(rmax, balls.R[i]);
    }
    const Vec3 ext = hi - lo;
    const double h = grid_edge(ext, 2.0 * rmax + skin, static_cast<std::size_t>(n));
    const int nx = static_cast<int>(cells_along(ext.x(), h)), ny = static_cast<int>(cells_along(ext.y(), h)),
              nz = static_cast<int>(cells_along(ext.z(), h));
    const std::int64_t ncell = static_cast<std::int64_t>(nx) * ny * nz;
    std::vector<Index> cell_of(n);
    std::vector<Index> cell_start(ncell + 1, 0);
    // in double before the cast: a ball beyond the largest double's reach lies in the last cell
    auto coord = [&](double v, double l, int m) { return static_cast<int>(std::min<double>(m - 1, std::floor((v - l) / h))); };
    for (std::int64_t i = 0; i < n; ++i) {
      const Vec3& p = balls.x[i];
      const std::int64_t c =
          (static_cast<std::int64_t>(coord(p.z(), lo.z(), nz)) * ny + coord(p.y(), lo.y(), ny)) * nx +
          coord(p.x(), lo.x(), nx);
      cell_of[i] = static_cast<Index>(c);
      ++cell_start[c + 1];
    }
    for (std::int64_t c = 0; c < ncell; ++c) cell_start[c + 1] += cell_start[c];
    std::vector<Index> cell_balls(n);
    {
      std::vector<Index> fill(cell_start.begin(), cell_start.end() - 1);
      for (std::int64_t i = 0; i < n; ++i) cell_balls[fill[cell_of[i]]++] = static_cast<Index>(i);
    }
    // Per ball i: its neighbours j > i, sorted, so the list is ordered by (a, b) whatever the threads.
    std::vector<Index> count(n + 1, 0);
    std::vector<std::vector<Index>> neigh_of_block;
    const std::int64_t block = 256;
    const std::int64_t nblocks = (n + block - 1) / block;
    neigh_of_block.resize(nblocks);
#pragma omp parallel for schedule(dynamic, 4) if (n > kParallelItems)
    for (std::int64_t bk = 0; bk < nblocks; ++bk) {
      std::vector<Index>& out = neigh_of_block[bk];
      std::vector<Index> mine;
      for (std::int64_t i = bk * block; i < std::min(n, (bk + 1) * block); ++i) {
        mine.clear();
        const Index c = cell_of[i];
        const int cx = c % nx, cy = (c / nx) % ny, cz = c / (nx * ny);
        for (int dz = -1; dz <= 1; ++dz) {
          const int z = cz + dz;
          if (z < 0 || z >= nz) continue;
          for (int dy = -1; dy <= 1; ++dy) {
            const int y = cy + dy;
            if (y < 0 || y >= ny) continue;
            for (int dx = -1; dx <= 1; ++dx) {
              const int x = cx + dx;
              if (x < 0 || x >= nx) continue;
              const std::int64_t cc = (static_cast<std::int64_t>(z) * ny + y) * nx + x;
              for (Index k = cell_start[cc]; k < cell_start[cc + 1]; ++k) {
                const Index j = cell_balls[k];
                if (j <= i) continue;
                const double cut = balls.R[i] + balls.R[j] + skin;
                if ((balls.x[j] - balls.x[i]).squaredNorm() < cut * cut) mine.push_back(j);
              }
            }
          }
        }
        std::sort(mine.begin(), mine.end());
        count[i + 1] = static_cast<Index>(mine.size());
        out.insert(out.end(), mine.begin(), mine.end());
      }
    }
    for (std::int64_t i = 0; i < n; ++i) count[i + 1] += count[i];
    fresh.resize(count[n]);
    std::int64_t k = 0;
    for (std::int64_t bk = 0; bk < nblocks; ++bk) {
      std::int64_t i = bk * block;
      for (std::size_t q = 0; q < neigh_of_block[bk].size(); ++q) {
        while (count[i + 1] <= k) ++i;
        fresh[k].a = static_cast<Index>(i);
        fresh[k].b = neigh_of_block[bk][q];
        ++k;
      }
    }
  }
  // Merge: both lists are sorted by (a, b); carry the state of persisting pairs and keep
  // bonded pairs and joint contacts in range that left the cutoff.
  std::vector<Pair> merged;
  merged.reserve(fresh.size() + 16);
  auto key = [](const Pair& p) { return (static_cast<std::uint64_t>(p.a) << 32) | static_cast<std::uint32_t>(p.b); };
  std::size_t io = 0, in = 0;
  while (io < pairs.size() || in < fresh.size()) {
    const bool take_old = in == fresh.size() || (io < pairs.size() && key(pairs[io]) < key(fresh[in]));
    const bool same = io < pairs.size() && in < fresh.size() && key(pairs[io]) == key(fresh[in]);
    if (same) {
      merged.push_back(pairs[io]);
      ++io, ++in;
    } else if (take_old) {
      const Pair& p = pairs[io++];
      const bool joined = p.joint >= 0 && joint_in_range((balls.x[p.b] - balls.x[p.a]).norm(), balls.R[p.a], balls.R[p.b]);
      if ((p.bond >= 0 && bonds[p.bond].intact) || joined) merged.push_back(p);
    } else {
      if (fresh_pairs) fresh_pairs->push_back(static_cast<Index>(merged.size()));
      merged.push_back(fresh[in++]);
    }
  }
  pairs.swap(merged);
  index(balls.size(), pairs);
  x_ref = balls.x;
  R_ref = balls.R;
  force_rebuild = false;
  ++builds;
}

void NeighborList::index(std::size_t n_balls, const std::vector<Pair>& pairs) {
  // CSR index: per ball, its pair entries in pair order.
  const std::int64_t n = static_cast<std::int64_t>(n_balls);
  ball_start.assign(n + 1, 0);
  for (const Pair& p : pairs) ++ball_start[p.a + 1], ++ball_start[p.b + 1];
  for (std::int64_t i = 0; i < n; ++i) ball_start[i + 1] += ball_start[i];
  ball_entry.resize(ball_start[n]);
  std::vector<Index> fill(ball_start.begin(), ball_start.end() - 1);
  for (std::size_t q = 0; q < pairs.size(); ++q) {
    ball_entry[fill[pairs[q].a]++] = static_cast<Index>(2 * q);
    ball_entry[fill[pairs[q].b]++] = static_cast<Index>(2 * q + 1);
  }
}

}  // namespace bpm
