// The team's radio: broadcast packets reach vehicles within the comms radius (measured at send
// time), after a fixed latency, each copy lost independently with a given probability (seeded).
#ifndef TACSIM_SRC_SENSING_COMMS_H_
#define TACSIM_SRC_SENSING_COMMS_H_

#include <Eigen/Core>
#include <random>
#include <vector>

#include "src/sensing/message.h"

namespace tacsim {

class YamlMap;

struct CommsConfig {
  double radius_m = 1e9;       // range [m] (unlimited by default)
  double latency_s = 0.0;      // delivery delay [s]
  double loss_prob = 0.0;      // probability that one copy is lost [0, 1)
};

// Reads the scenario's `comms:` section over `c` (absent keys keep c's value); errors name file,
// line and key.
void ReadCommsConfig(YamlMap& m, CommsConfig* c);

struct CommsStats {
  long sent = 0;               // broadcasts
  long delivered = 0;          // copies delivered
  long lost = 0;               // copies dropped by loss
  long out_of_range = 0;       // copies not sent: receiver beyond the radius
};

class CommsChannel {
 public:
  CommsChannel(const CommsConfig& config, int num_vehicles, uint64_t seed);
  // Broadcast from `sender` at time t_s; positions are every vehicle's true position (range check).
  void Broadcast(const Message& m, double t_s, const std::vector<Eigen::Vector3d>& positions,
                 const std::vector<bool>& alive);
  // Messages for `receiver` whose delivery time is <= t_s (removed from the queue). It touches
  // only that receiver's queue and count: different receivers may collect on different threads.
  std::vector<Message> Collect(int receiver, double t_s);
  CommsStats stats() const;

 private:
  struct InFlight {
    double deliver_s;
    Message msg;
  };
  CommsConfig config_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::vector<std::vector<InFlight>> queues_;
  std::vector<long> delivered_;  // per receiver
  CommsStats stats_;             // all but delivered
};

}  // namespace tacsim

#endif  // TACSIM_SRC_SENSING_COMMS_H_
