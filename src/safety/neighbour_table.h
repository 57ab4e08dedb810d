// What one vehicle knows of the others: the newest prediction received from each sender, kept in
// a uniform hash grid over the predictions' first samples, so that the candidates near the
// vehicle are found in O(local density) instead of scanning the team. A query covers the cells
// within `range + the largest reach held` (reach: how far a prediction moves from its first
// sample), so fast neighbours are found however small the cells.
#ifndef TACSIM_SRC_SAFETY_NEIGHBOUR_TABLE_H_
#define TACSIM_SRC_SAFETY_NEIGHBOUR_TABLE_H_

#include <Eigen/Core>
#include <cstdint>
#include <set>
#include <unordered_map>
#include <vector>

#include "src/sensing/prediction.h"

namespace tacsim {

class NeighbourTable {
 public:
  NeighbourTable(int team_size, double cell_m);
  // Keeps `p` from `sender` if it is newer than what is held. Returns whether it was kept.
  bool Offer(int sender, const PredictedTrajectory& p);
  // Forgets a sender (landed, removed).
  void Forget(int sender);
  // Senders whose first sample lies in the cells within range_m + MaxReach() of `xy` (a superset
  // of all whose prediction comes within range_m of xy), in ascending sender order.
  void Candidates(const Eigen::Vector2d& xy, double range_m, std::vector<int>* out) const;
  double MaxReach() const { return reaches_.empty() ? 0.0 : *reaches_.rbegin(); }
  double Reach(int sender) const { return reach_[sender]; }
  // The held prediction's straight-line fit (PredictedTrajectory::HorizontalDrift).
  const PredictedTrajectory::Drift& Drift(int sender) const { return drift_[sender]; }
  const PredictedTrajectory* Get(int sender) const {
    return has_[sender] ? &latest_[sender] : nullptr;
  }
  double cell_m() const { return cell_m_; }

 private:
  int64_t Cell(double v) const;
  int64_t Key(const Eigen::Vector2d& xy) const { return Pack(Cell(xy.x()), Cell(xy.y())); }
  static int64_t Pack(int64_t cx, int64_t cy) { return (cx << 32) ^ (cy & 0xffffffffll); }
  double cell_m_;
  std::vector<PredictedTrajectory> latest_;
  std::vector<char> has_;
  std::vector<int64_t> key_;
  std::vector<double> reach_;
  std::vector<PredictedTrajectory::Drift> drift_;
  std::multiset<double> reaches_;
  std::unordered_map<int64_t, std::vector<int>> cells_;
};

}  // namespace tacsim

#endif  // TACSIM_SRC_SAFETY_NEIGHBOUR_TABLE_H_
