#include "src/sensing/comms.h"

namespace tacsim {

CommsChannel::CommsChannel(const CommsConfig& config, int num_vehicles, uint64_t seed)
    : config_(config), rng_(seed), queues_(num_vehicles), delivered_(num_vehicles, 0) {}

CommsStats CommsChannel::stats() const {
  CommsStats s = stats_;
  for (long d : delivered_) s.delivered += d;
  return s;
}

void CommsChannel::Broadcast(const Message& m, double t_s,
                             const std::vector<Eigen::Vector3d>& positions,
                             const std::vector<bool>& alive) {
  ++stats_.sent;
  for (int r = 0; r < static_cast<int>(queues_.size()); ++r) {
    if (r == m.sender || !alive[r]) continue;
    if ((positions[r] - positions[m.sender]).norm() > config_.radius_m) {
      ++stats_.out_of_range;
      continue;
    }
    // One draw per copy, in a fixed order: deterministic for a seed.
    if (config_.loss_prob > 0.0 && uniform_(rng_) < config_.loss_prob) {
      ++stats_.lost;
      continue;
    }
    queues_[r].push_back({t_s + config_.latency_s, m});
  }
}

std::vector<Message> CommsChannel::Collect(int receiver, double t_s) {
  std::vector<Message> out;
  auto& q = queues_[receiver];
  std::vector<InFlight> keep;
  for (auto& f : q) {
    if (f.deliver_s <= t_s + 1e-9) {
      out.push_back(std::move(f.msg));
      ++delivered_[receiver];
    } else {
      keep.push_back(std::move(f));
    }
  }
  q.swap(keep);
  return out;
}

}  // namespace tacsim
