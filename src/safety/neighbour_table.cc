#include "src/safety/neighbour_table.h"

#include <algorithm>
#include <cmath>

namespace tacsim {

NeighbourTable::NeighbourTable(int team_size, double cell_m)
    : cell_m_(cell_m), latest_(team_size), has_(team_size, 0), key_(team_size, 0), reach_(team_size, 0.0),
      drift_(team_size) {}

// Clamped so that a wild (but finite) position cannot overflow the packed key.
int64_t NeighbourTable::Cell(double v) const {
  return static_cast<int64_t>(std::floor(std::clamp(v / cell_m_, -1e9, 1e9)));
}

bool NeighbourTable::Offer(int sender, const PredictedTrajectory& p) {
  if (sender < 0 || sender >= static_cast<int>(latest_.size()) || p.empty()) return false;
  if (!p.position_m.front().allFinite()) return false;
  if (has_[sender] && p.stamp_s <= latest_[sender].stamp_s) return false;
  const int64_t k = Key(p.position_m.front().head<2>());
  if (!has_[sender] || key_[sender] != k) {
    if (has_[sender]) Forget(sender);
    auto& cell = cells_[k];
    cell.insert(std::lower_bound(cell.begin(), cell.end(), sender), sender);
    key_[sender] = k;
    has_[sender] = 1;
    reach_[sender] = 0.0;
    reaches_.insert(0.0);
  }
  latest_[sender] = p;
  reaches_.erase(reaches_.find(reach_[sender]));
  reach_[sender] = p.Reach();
  reaches_.insert(reach_[sender]);
  drift_[sender] = p.HorizontalDrift();
  return true;
}

void NeighbourTable::Forget(int sender) {
  if (!has_[sender]) return;
  auto it = cells_.find(key_[sender]);
  if (it != cells_.end()) {
    auto& v = it->second;
    v.erase(std::lower_bound(v.begin(), v.end(), sender));
    if (v.empty()) cells_.erase(it);
  }
  reaches_.erase(reaches_.find(reach_[sender]));
  has_[sender] = 0;
}

void NeighbourTable::Candidates(const Eigen::Vector2d& xy, double range_m, std::vector<int>* out) const {
  out->clear();
  const double range = range_m + MaxReach();
  const int64_t rings = static_cast<int64_t>(std::ceil(range / cell_m_));
  if ((2 * rings + 1) * (2 * rings + 1) > static_cast<int64_t>(cells_.size())) {
    // More cells to probe than occupied cells: test every known sender's cell instead, in sender
    // order (a cell's members are exactly the senders with its key).
    const int64_t cx = Cell(xy.x() - range), cx1 = Cell(xy.x() + range);
    const int64_t cy = Cell(xy.y() - range), cy1 = Cell(xy.y() + range);
    for (size_t j = 0; j < has_.size(); ++j) {
      if (!has_[j]) continue;
      const int64_t kx = key_[j] >> 32, ky = static_cast<int32_t>(key_[j] & 0xffffffffll);
      if (kx >= cx && kx <= cx1 && ky >= cy && ky <= cy1) out->push_back(static_cast<int>(j));
    }
    return;
  } else {
    const int64_t cx = Cell(xy.x()), cy = Cell(xy.y());
    for (int64_t dx = -rings; dx <= rings; ++dx) {
      for (int64_t dy = -rings; dy <= rings; ++dy) {
        auto it = cells_.find(Pack(cx + dx, cy + dy));
        if (it != cells_.end()) out->insert(out->end(), it->second.begin(), it->second.end());
      }
    }
  }
  std::sort(out->begin(), out->end());
}

}  // namespace tacsim
