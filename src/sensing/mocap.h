// Motion-capture pose model (the thesis' lab used an OptiTrack-style system, sec. 2.5): the
// vehicle's pose sampled at a fixed rate, with Gaussian noise, a fixed latency and dropped frames
// (occlusion, in bursts). The frames feed either the onboard Kalman filter (src/estimation/) or,
// on the old path kept for comparison, Estimate(): velocity by differencing consecutive (noisy)
// samples through a first-order low-pass; body rates from the gyro (true rate + Gaussian noise).
#ifndef TACSIM_SRC_SENSING_MOCAP_H_
#define TACSIM_SRC_SENSING_MOCAP_H_

#include <deque>
#include <random>

#include "src/vehicle/state.h"

namespace tacsim {

class YamlMap;

struct MocapConfig {
  double rate_hz = 100.0;              // frame rate [Hz]; frames are captured at the first physics
                                       // step at or after each frame instant (jitter < 1 step)
  double position_noise_m = 0.0;       // standard deviation per axis [m]
  double attitude_noise_rad = 0.0;     // standard deviation per axis [rad]
  double gyro_noise_radps = 0.0;       // old path only: gyro white noise per axis [rad/s]
  double latency_s = 0.0;              // delay from capture to availability on board [s]
  double velocity_cutoff_hz = 20.0;    // old path only: low-pass on the differenced velocity [Hz]
  double dropout_prob = 0.0;           // long-run fraction of frames lost [0, 0.5]
  double dropout_burst_frames = 1.0;   // mean length of a run of lost frames [frames]
};

// Reads a scenario's `mocap:` section over `c` (absent keys keep c's value); errors name file,
// line and key.
void ReadMocapConfig(YamlMap& m, MocapConfig* c);

// One motion-capture frame as the vehicle receives it: the pose and its capture time.
struct MocapFrame {
  double t_s = 0.0;                    // capture time [s]
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();  // truth, only to initialize the old path
};

class MocapModel {
 public:
  // `seed` drives the pose noise, `dropout_seed` the occlusion process (separate streams, so
  // turning dropouts on does not change the noise sequence).
  MocapModel(const MocapConfig& config, uint64_t seed, uint64_t dropout_seed = 0x5DEECE66Dull);
  // Feeds the true state at time t_s; call at least at the frame rate (extra calls are ignored
  // until the next frame instant).
  void Observe(double t_s, const RigidBodyState& truth);
  // The oldest frame available at time t_s (latency applied), removed from the queue.
  bool PopAvailable(double t_s, MocapFrame* frame);
  // Old path: the differenced, low-pass-filtered estimate available at time t_s. Before the first
  // frame is available, the first true state seen (an initialized estimator).
  RigidBodyState Estimate(double t_s, const RigidBodyState& truth_for_gyro);
  const MocapConfig& config() const { return config_; }
  long frames_captured() const { return captured_; }
  long frames_dropped() const { return dropped_; }

 private:
  bool DropNext();
  MocapConfig config_;
  std::mt19937_64 rng_, dropout_rng_;
  std::normal_distribution<double> unit_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::deque<MocapFrame> pending_;
  RigidBodyState current_;
  bool have_current_ = false;
  bool have_prev_sample_ = false;
  bool in_burst_ = false;
  long captured_ = 0, dropped_ = 0;
  Eigen::Vector3d prev_pos_ = Eigen::Vector3d::Zero();
  double prev_t_ = 0.0;
  Eigen::Vector3d vel_filt_ = Eigen::Vector3d::Zero();
  double next_sample_t_ = 0.0;
};

}  // namespace tacsim

#endif  // TACSIM_SRC_SENSING_MOCAP_H_
