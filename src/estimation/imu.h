// Strapdown IMU model at the low-level rate: accelerometer (specific force) and gyro (body rate)
// in the body frame, each with white noise and a bias random walk, plus a turn-on bias residual.
// The sample over [t - dt, t] is the interval's mean: specific force from the change of the true
// velocity, rate the mean of the true body rates seen (an integrating, delta-v / delta-theta IMU).
#ifndef TACSIM_SRC_ESTIMATION_IMU_H_
#define TACSIM_SRC_ESTIMATION_IMU_H_

#include <random>

#include "src/vehicle/state.h"

namespace tacsim {

class YamlMap;

// Defaults: InvenSense MPU-6000/6050 (Product Specification PS-MPU-6000A-00 rev. 3.4, sec. 6.1
// and 6.2): gyro rate noise spectral density 0.005 deg/s/sqrt(Hz), accelerometer noise power
// spectral density 400 ug/sqrt(Hz). That datasheet gives no bias instability: the random-walk
// strengths and the residual turn-on biases (after the usual at-rest calibration before take-off;
// the raw zero-rate / zero-g tolerances are +-20 deg/s and +-50 mg) are assumptions of
// consumer-MEMS magnitude, not datasheet figures.
struct ImuConfig {
  double accel_noise_density = 400e-6 * 9.80665;         // [m/s^2/sqrt(Hz)]
  double accel_bias_random_walk = 1e-3;                  // [m/s^3/sqrt(Hz)] (assumed)
  double accel_bias_init_mps2 = 0.02;                    // residual turn-on bias, std per axis (assumed)
  double gyro_noise_density = 0.005 * 3.14159265358979 / 180.0;  // [rad/s/sqrt(Hz)]
  double gyro_bias_random_walk = 1e-4;                   // [rad/s^2/sqrt(Hz)] (assumed)
  double gyro_bias_init_radps = 0.002;                   // residual turn-on bias, std per axis (assumed)
  bool ideal = false;                                    // no noise, no bias (error-budget baseline)
};

// Reads a scenario's `imu:` section over `c` (absent keys keep c's value); errors name file, line
// and key.
void ReadImuConfig(YamlMap& m, ImuConfig* c);

struct ImuSample {
  double t_s = 0.0;                                      // end of the interval [s]
  double dt_s = 0.0;                                     // interval length [s]
  Eigen::Vector3d specific_force_mps2 = Eigen::Vector3d::Zero();  // body frame
  Eigen::Vector3d rate_radps = Eigen::Vector3d::Zero();           // body frame
};

class ImuModel {
 public:
  ImuModel(const ImuConfig& config, double gravity_mps2, uint64_t seed);
  // Accumulates the true state at every physics step (for the interval mean of the body rate).
  void Observe(double t_s, const RigidBodyState& truth);
  // The sample for (previous Sample() call, t_s]. The first call only starts the first interval
  // and returns false.
  bool Sample(double t_s, const RigidBodyState& truth, ImuSample* out);
  const Eigen::Vector3d& accel_bias() const { return accel_bias_; }
  const Eigen::Vector3d& gyro_bias() const { return gyro_bias_; }
  const ImuConfig& config() const { return config_; }

 private:
  Eigen::Vector3d Gauss();
  ImuConfig config_;
  double gravity_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_{0.0, 1.0};
  Eigen::Vector3d accel_bias_, gyro_bias_;
  bool started_ = false;
  double t_prev_ = 0.0;
  Eigen::Vector3d v_prev_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate_sum_ = Eigen::Vector3d::Zero();
  int rate_n_ = 0;
};

}  // namespace tacsim

#endif  // TACSIM_SRC_ESTIMATION_IMU_H_
