// The onboard filter against independent answers:
// - its delayed fusion horizon against the structure the header says it equals, a state buffer
//   that re-propagates after each delayed frame, built here from zero-latency copies of the filter
//   (the same Propagate / Fuse, so any difference is the horizon's bookkeeping), at 40 ms latency
//   on a path with several m/s^2 of acceleration and a fast turn;
// - its attitude, gyro bias and body rate against the truth, with a large gyro bias to find;
// - its non-finite restart: a NaN IMU sample never reaches the output.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <deque>
#include <vector>

#include "src/estimation/vehicle_sensing.h"
#include "tests/nan_aware.h"

namespace tacsim {
namespace {

constexpr double kG = 9.81;
constexpr double kPhysicsDt = 0.001;  // 1 kHz physics clock
constexpr int kStepsPerTick = 5;      // 200 Hz low-level / IMU

// A fast path: 0.6 m at 3 rad/s (5.4 m/s^2 peak) in x, 0.4 m at 2.5 rad/s in y, a vertical bob,
// and a body turning at up to ~1 rad/s about a slowly changing axis. Closed form everywhere.
RigidBodyState FastPath(double t) {
  RigidBodyState s;
  s.position_m = {0.6 * std::sin(3.0 * t), 0.4 * std::sin(2.5 * t + 0.3), 0.8 + 0.15 * std::sin(2.0 * t)};
  s.velocity_mps = {1.8 * std::cos(3.0 * t), 1.0 * std::cos(2.5 * t + 0.3), 0.3 * std::cos(2.0 * t)};
  // Attitude: yaw at 0.8 rad/s times a roll oscillation; body rate from q' = q (0, w) / 2, here by
  // composing two rotations with known rates: q = Rz(0.8 t) Rx(0.3 sin(1.5 t)), so
  // w_body = Rx^T (0, 0, 0.8) + (0.45 cos(1.5 t), 0, 0).
  const double roll = 0.3 * std::sin(1.5 * t), roll_rate = 0.45 * std::cos(1.5 * t);
  const Eigen::AngleAxisd yaw(0.8 * t, Eigen::Vector3d::UnitZ()), rx(roll, Eigen::Vector3d::UnitX());
  s.attitude = Eigen::Quaterniond(yaw * rx);
  s.body_rate_radps = rx.toRotationMatrix().transpose() * Eigen::Vector3d(0, 0, 0.8) + Eigen::Vector3d(roll_rate, 0, 0);
  return s;
}

MocapConfig Mocap(double latency_s) {
  MocapConfig c;
  c.rate_hz = 100;
  c.position_noise_m = 0.001;
  c.attitude_noise_rad = 0.003;
  c.latency_s = latency_s;
  return c;
}

EstimatorConfig Ekf() {
  EstimatorConfig e;
  e.type = EstimatorConfig::Type::kEkf;
  return e;
}

double AngleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return Eigen::AngleAxisd(a.conjugate() * b).angle();
}

// The sensors on the fast path, stepped on the 1 kHz clock: Next() advances one physics step and,
// at a 200 Hz tick with an IMU sample, returns true with the sample, the frames that arrived and
// the truth.
struct Sensors {
  MocapModel mocap;
  ImuModel imu;
  int k = 0;
  Sensors(const MocapConfig& mc, const ImuConfig& ic) : mocap(mc, 3, 4), imu(ic, kG, 5) {}
  bool Next(double* t, RigidBodyState* truth, std::vector<MocapFrame>* frames, ImuSample* s) {
    *t = k * kPhysicsDt;
    *truth = FastPath(*t);
    mocap.Observe(*t, *truth);
    imu.Observe(*t, *truth);
    if (k++ % kStepsPerTick != 0) return false;
    frames->clear();
    MocapFrame f;
    while (mocap.PopAvailable(*t, &f)) frames->push_back(f);
    return imu.Sample(*t, *truth, s);
  }
};

// The oracle: a filter with no fusion horizon (latency 0) that keeps a copy of itself after every
// IMU sample. A frame captured at t_c (arriving latency later) rewinds to the copy at t_c, is fused
// there, and every later sample is propagated again (mean and covariance) up to now.
class ReplayingFilter {
 public:
  ReplayingFilter(const EkfTuning& zero_latency, const RigidBodyState& t0) : first_(zero_latency, kG) {
    first_.Initialize(0.0, t0.position_m, t0.velocity_mps, t0.attitude);
    history_.push_back({0.0, first_, ImuSample{}});
  }
  // One tick: the frames that arrived, then the new sample; returns the current-time estimate.
  RigidBodyState Step(const ImuSample& s, const std::vector<MocapFrame>& frames) {
    for (const MocapFrame& f : frames) Replay(f);
    MocapImuEkf now = history_.back().filter;
    const RigidBodyState out = now.Step(s, nullptr, 0);
    history_.push_back({s.t_s, now, s});
    while (history_.size() > 100) history_.pop_front();  // 0.5 s, far beyond the latency
    return out;
  }
  int replays() const { return replays_; }

 private:
  struct Entry {
    double t_s;
    MocapImuEkf filter;  // after the sample ending at t_s
    ImuSample sample;
  };
  void Replay(const MocapFrame& f) {
    size_t j = 0;
    while (j < history_.size() && std::fabs(history_[j].t_s - f.t_s) > 1e-7) ++j;
    ASSERT_LT(j + 1, history_.size()) << "no state stored at the frame's capture time " << f.t_s;
    MocapImuEkf x = history_[j].filter;
    for (size_t i = j + 1; i < history_.size(); ++i) {
      // The first re-propagated sample carries the frame: fused at the copy's time (t_c), then
      // propagated over the sample.
      x.Step(history_[i].sample, i == j + 1 ? &f : nullptr, i == j + 1 ? 1 : 0);
      history_[i].filter = x;
    }
    ++replays_;
  }
  MocapImuEkf first_;
  std::deque<Entry> history_;
  int replays_ = 0;
};

// The delayed fusion horizon + output predictor equals the re-propagating state buffer, at every
// tick, to rounding; and both are much closer to the truth than the frames' age would allow.
TEST(EkfOracleTest, DelayedHorizonEqualsAStateBufferThatRepropagates) {
  constexpr double kLatency = 0.04;
  const MocapConfig mc = Mocap(kLatency);
  const ImuConfig ic;  // MPU-6000 noise and biases
  Sensors sensors(mc, ic);
  MocapImuEkf horizon(MocapImuEkf::Tuning(mc, ic, Ekf()), kG);
  EkfTuning zero = MocapImuEkf::Tuning(mc, ic, Ekf());
  zero.latency_s = 0.0;
  const RigidBodyState t0 = FastPath(0.0);
  horizon.Initialize(0.0, t0.position_m, t0.velocity_mps, t0.attitude);
  ReplayingFilter oracle(zero, t0);
  double worst_p = 0.0, worst_v = 0.0, worst_q = 0.0, worst_w = 0.0, worst_truth = 0.0, worst_lag = 0.0;
  int ticks = 0;
  std::vector<MocapFrame> frames;
  for (int k = 0; k <= 10000; ++k) {
    double t;
    RigidBodyState truth;
    ImuSample s;
    if (!sensors.Next(&t, &truth, &frames, &s)) continue;
    const RigidBodyState a = horizon.Step(s, frames.data(), static_cast<int>(frames.size()));
    const RigidBodyState b = oracle.Step(s, frames);
    ASSERT_TRUE(a.position_m.allFinite() && a.velocity_mps.allFinite() && a.attitude.coeffs().allFinite());
    worst_p = testing::MaxOrNaN(worst_p, (a.position_m - b.position_m).norm());
    worst_v = testing::MaxOrNaN(worst_v, (a.velocity_mps - b.velocity_mps).norm());
    worst_q = testing::MaxOrNaN(worst_q, AngleBetween(a.attitude, b.attitude));
    worst_w = testing::MaxOrNaN(worst_w, (a.body_rate_radps - b.body_rate_radps).norm());
    if (t >= 1.0) {
      worst_truth = testing::MaxOrNaN(worst_truth, (a.position_m - truth.position_m).norm());
      worst_lag = testing::MaxOrNaN(worst_lag, (FastPath(t - kLatency).position_m - truth.position_m).norm());
    }
    ++ticks;
  }
  std::printf("40 ms latency, fast path: horizon vs re-propagating buffer: %.2e m, %.2e m/s, %.2e rad, "
              "%.2e rad/s; estimate vs truth %.2f mm (the frames' age alone: %.0f mm); %d replays\n",
              worst_p, worst_v, worst_q, worst_w, 1e3 * worst_truth, 1e3 * worst_lag, oracle.replays());
  ASSERT_EQ(ticks, 2000);
  EXPECT_GT(oracle.replays(), 990);  // every frame from t = 0 to 9.96 s
  // Equal to rounding: the same samples and frames in the same order through the same arithmetic.
  EXPECT_LT(worst_p, 1e-9);
  EXPECT_LT(worst_v, 1e-9);
  EXPECT_LT(worst_q, 1e-9);
  EXPECT_LT(worst_w, 1e-9);
  // And the equality means something: the frames are ~7 cm old at this speed, the estimate is
  // within a few mm of the truth.
  EXPECT_GT(worst_lag, 0.06);
  EXPECT_LT(worst_truth, 0.006);
}

// Attitude, gyro bias and body rate against the truth: a gyro turned on with a 0.02 rad/s bias
// per axis (ten times the default residual) on the fast path. The filter finds the bias (it is
// observable through the mocap attitude), so the attitude stays within the mocap's noise and the
// body rate it hands the controller is the true rate to the gyro's noise.
TEST(EkfOracleTest, AttitudeGyroBiasAndBodyRateTrackTheTruth) {
  const MocapConfig mc = Mocap(0.015);
  ImuConfig ic;
  ic.gyro_bias_init_radps = 0.02;
  VehicleSensing vs(mc, ic, Ekf(), kG, 11, 12, 13);
  double worst_q = 0.0, worst_w = 0.0, worst_bias = 0.0, sum_q2 = 0.0;
  int n = 0;
  double raw_rate_err = 0.0;
  for (int k = 0; k <= 30000; ++k) {
    const double t = k * kPhysicsDt;
    const RigidBodyState truth = FastPath(t);
    vs.Observe(t, truth);
    if (k % kStepsPerTick != 0) continue;
    const RigidBodyState e = vs.Estimate(t, truth);
    ASSERT_TRUE(e.attitude.coeffs().allFinite() && e.body_rate_radps.allFinite()) << "t " << t;
    if (t < 10.0) continue;  // the bias converges over the first seconds (its std starts at 0.02)
    const double dq = AngleBetween(e.attitude, truth.attitude);
    worst_q = testing::MaxOrNaN(worst_q, dq);
    sum_q2 += dq * dq;
    ++n;
    worst_w = testing::MaxOrNaN(worst_w, (e.body_rate_radps - truth.body_rate_radps).norm());
    worst_bias = testing::MaxOrNaN(worst_bias, (vs.ekf().filter().bg - vs.imu().gyro_bias()).norm());
  }
  raw_rate_err = vs.imu().gyro_bias().norm();
  const double rms_q = std::sqrt(sum_q2 / n);
  std::printf("gyro bias %.1f mrad/s: attitude error RMS %.2f mrad (max %.2f), bias error max %.2f mrad/s, "
              "body rate error max %.2f mrad/s\n",
              1e3 * raw_rate_err, 1e3 * rms_q, 1e3 * worst_q, 1e3 * worst_bias, 1e3 * worst_w);
  ASSERT_GT(raw_rate_err, 0.02);  // a bias worth finding: uncorrected, the rate is this far off
  EXPECT_LT(worst_bias, 0.1 * raw_rate_err);
  // The rate error: what is left of the bias plus the gyro's white noise per 200 Hz sample
  // (0.087 mrad/s/sqrt(Hz) * sqrt(200 Hz) = 1.23 mrad/s per axis): the largest 3-D norm of 4000
  // samples is about 4.7 sigma (5.8 mrad/s); 9 mrad/s allows 6.5 sigma and the bias residual,
  // where the uncorrected bias alone is 34 mrad/s.
  EXPECT_LT(worst_w, 0.009);
  // The attitude: the 3 mrad frames averaged (RMS below one frame's 3-D noise, 5.2 mrad); an
  // uncorrected 0.02 rad/s bias would integrate to radians over the 20 s.
  EXPECT_LT(rms_q, 0.003);
  EXPECT_LT(worst_q, 0.01);
}

// A non-finite IMU sample (a broken sensor) never reaches the controller: the filter restarts at
// rest from its last good estimate, and fuses the next frames from there.
TEST(EkfOracleTest, NonFiniteSampleRestartsFromTheLastGoodEstimate) {
  const MocapConfig mc = Mocap(0.015);
  const ImuConfig ic;
  Sensors sensors(mc, ic);
  MocapImuEkf ekf(MocapImuEkf::Tuning(mc, ic, Ekf()), kG);
  const RigidBodyState t0 = FastPath(0.0);
  ekf.Initialize(0.0, t0.position_m, t0.velocity_mps, t0.attitude);
  RigidBodyState last;
  bool restarted = false;
  double worst_after = 0.0;
  std::vector<MocapFrame> frames;
  for (int k = 0; k <= 8000; ++k) {
    double t;
    RigidBodyState truth;
    ImuSample s;
    if (!sensors.Next(&t, &truth, &frames, &s)) continue;
    if (k == 3000) s.specific_force_mps2.x() = std::nan("");
    const RigidBodyState e = ekf.Step(s, frames.data(), static_cast<int>(frames.size()));
    ASSERT_TRUE(e.position_m.allFinite() && e.velocity_mps.allFinite() && e.attitude.coeffs().allFinite() &&
                e.body_rate_radps.allFinite())
        << "t " << t;
    if (k == 3000) {
      restarted = true;
      // At rest, where the last good estimate was (one tick before).
      EXPECT_EQ(e.velocity_mps, Eigen::Vector3d::Zero());
      EXPECT_EQ(e.position_m, last.position_m);
      EXPECT_LT(AngleBetween(e.attitude, last.attitude), 1e-12);
      EXPECT_TRUE(ekf.filter().p.allFinite() && ekf.translation_covariance().allFinite() &&
                  ekf.attitude_covariance().allFinite());
    }
    last = e;
    if (t >= 4.0) worst_after = testing::MaxOrNaN(worst_after, (e.position_m - truth.position_m).norm());
  }
  ASSERT_TRUE(restarted);
  std::printf("after a NaN sample at 3 s: worst position error from 4 s on %.2f mm\n", 1e3 * worst_after);
  // It re-converges on the frames within a second (the velocity starts 1.8 m/s off).
  EXPECT_TRUE(std::isfinite(worst_after));
  EXPECT_LT(worst_after, 0.01);
}

}  // namespace
}  // namespace tacsim
