// The onboard estimator against an analytic trajectory (its truth known at every instant):
// consistency (NEES inside chi-square bounds), latency compensation against none, dropouts, and
// the estimate's error at 1 mm mocap noise; the occlusion model against its stationary law.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "src/estimation/vehicle_sensing.h"
#include "tests/nan_aware.h"
#include "tests/normal_sample.h"

namespace tacsim {
namespace {

constexpr double kG = 9.81;
constexpr double kPhysicsDt = 0.001;  // 1 kHz physics clock
constexpr int kStepsPerTick = 5;      // 200 Hz low-level / IMU

// A smooth 3-D path with a constant body rate: position, velocity and attitude in closed form.
RigidBodyState Truth(double t) {
  RigidBodyState s;
  s.position_m = {0.5 * std::sin(0.7 * t), 0.4 * std::sin(0.5 * t + 1.0), 0.6 + 0.1 * std::sin(1.1 * t)};
  s.velocity_mps = {0.35 * std::cos(0.7 * t), 0.2 * std::cos(0.5 * t + 1.0), 0.11 * std::cos(1.1 * t)};
  const Eigen::Vector3d w(0.05, -0.04, 0.2);
  s.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(w.norm() * t, w.normalized()));
  s.body_rate_radps = w;
  return s;
}

struct FlightRun {
  std::vector<double> pos_err2, vel_err2;  // current-time squared errors per tick (after 2 s)
  std::vector<double> nees;                // [p, v] NEES at the fusion horizon, once per second
  double max_pos_err = 0.0;
  std::vector<double> trace_pp;            // trace of the position covariance per tick
};

FlightRun Fly(const MocapConfig& mc, const ImuConfig& ic, const EstimatorConfig& ec, uint64_t seed, double duration_s) {
  VehicleSensing vs(mc, ic, ec, kG, seed, seed + 1000, seed + 2000);
  FlightRun r;
  const int n = static_cast<int>(duration_s / kPhysicsDt);
  for (int k = 0; k <= n; ++k) {
    const double t = k * kPhysicsDt;
    const RigidBodyState truth = Truth(t);
    vs.Observe(t, truth);
    if (k % kStepsPerTick != 0) continue;
    const RigidBodyState e = vs.Estimate(t, truth);
    if (t < 2.0) continue;
    const double ep = (e.position_m - truth.position_m).norm();
    r.pos_err2.push_back(ep * ep);
    r.vel_err2.push_back((e.velocity_mps - truth.velocity_mps).squaredNorm());
    r.max_pos_err = testing::MaxOrNaN(r.max_pos_err, ep);
    if (ec.type == EstimatorConfig::Type::kEkf) {
      r.trace_pp.push_back(vs.ekf().translation_covariance().block<3, 3>(0, 0).trace());
      if (k % 1000 == 0) {
        const EkfState& x = vs.ekf().filter();
        const RigidBodyState th = Truth(x.t_s);
        Eigen::Matrix<double, 6, 1> err;
        err << x.p - th.position_m, x.v - th.velocity_mps;
        const Eigen::Matrix<double, 6, 6> P = vs.ekf().translation_covariance().block<6, 6>(0, 0);
        r.nees.push_back(err.dot(P.ldlt().solve(err)));
      }
    }
  }
  return r;
}

double Rms(const std::vector<double>& sq) {
  double s = 0.0;
  for (double v : sq) s += v;
  return std::sqrt(s / static_cast<double>(sq.size()));
}

MocapConfig LabMocap(double noise_m, double latency_s) {
  MocapConfig c;
  c.rate_hz = 100;
  c.position_noise_m = noise_m;
  c.attitude_noise_rad = 0.003;
  c.latency_s = latency_s;
  return c;
}

EstimatorConfig Ekf(bool compensate = true) {
  EstimatorConfig e;
  e.type = EstimatorConfig::Type::kEkf;
  e.compensate_latency = compensate;
  return e;
}

// Monte Carlo NEES (Bar-Shalom, Li & Kirubarajan 2001, sec. 5.4): over M runs the mean NEES of an
// n-dimensional consistent estimate is chi^2(M n) / M. Two-sided 99 % bounds for M n = 240 by the
// Wilson-Hilferty approximation: chi^2_p(k) ~ k (1 - 2/(9k) + z_p sqrt(2/(9k)))^3.
TEST(EstimationTest, NeesWithinChiSquareBounds) {
  const int M = 40, n = 6;
  const double k = M * n;
  auto chi2 = [&](double z) { return k * std::pow(1.0 - 2.0 / (9.0 * k) + z * std::sqrt(2.0 / (9.0 * k)), 3.0); };
  const double lo = chi2(-2.576) / M, hi = chi2(2.576) / M;
  std::vector<double> mean_nees;
  for (int m = 0; m < M; ++m) {
    const FlightRun r = Fly(LabMocap(0.001, 0.015), ImuConfig{}, Ekf(), 100 + m, 20.0);
    if (mean_nees.empty()) mean_nees.assign(r.nees.size(), 0.0);
    for (size_t i = 0; i < r.nees.size(); ++i) mean_nees[i] += r.nees[i] / M;
  }
  int inside = 0;
  double overall = 0.0;
  for (double v : mean_nees) {
    std::printf(" %.2f", v);
    inside += v >= lo && v <= hi;
    overall += v / mean_nees.size();
  }
  std::printf("NEES [p v], %d runs: mean %.2f (n = %d), %d of %zu checkpoints inside [%.2f, %.2f]\n", M, overall,
              n, inside, mean_nees.size(), lo, hi);
  // 99 % bounds: at most one of the ten checkpoints may fall outside by chance.
  EXPECT_GE(inside, static_cast<int>(mean_nees.size()) - 1);
  EXPECT_GT(overall, lo);
  EXPECT_LT(overall, hi);
}

TEST(EstimationTest, LatencyCompensationBeatsNone) {
  const MocapConfig mc = LabMocap(0.001, 0.04);
  const FlightRun with = Fly(mc, ImuConfig{}, Ekf(true), 7, 20.0);
  const FlightRun without = Fly(mc, ImuConfig{}, Ekf(false), 7, 20.0);
  const double e_with = Rms(with.pos_err2), e_without = Rms(without.pos_err2);
  std::printf("40 ms latency: position RMS %.2f mm compensated, %.2f mm not\n", 1e3 * e_with, 1e3 * e_without);
  // Uncompensated, the estimate trails by about |v| * latency (|v| ~ 0.3 m/s: ~1 cm); compensated,
  // only the noise and the IMU drift over the 40 ms of prediction remain.
  EXPECT_LT(e_with, 0.25 * e_without);
  EXPECT_LT(e_with, 0.002);
  EXPECT_GT(e_without, 0.005);
}

TEST(EstimationTest, SurvivesDropouts) {
  MocapConfig mc = LabMocap(0.001, 0.015);
  mc.dropout_prob = 0.3;
  mc.dropout_burst_frames = 40;  // 0.4 s occlusions on average
  const FlightRun drop = Fly(mc, ImuConfig{}, Ekf(), 11, 30.0);
  const FlightRun clean = Fly(LabMocap(0.001, 0.015), ImuConfig{}, Ekf(), 11, 30.0);
  std::printf("30 %% dropouts in 0.4 s bursts: position RMS %.2f mm (max %.2f), clean %.2f mm\n",
              1e3 * Rms(drop.pos_err2), 1e3 * drop.max_pos_err, 1e3 * Rms(clean.pos_err2));
  // Geometric bursts of mean 0.4 s include outages of 1-2 s; IMU dead reckoning drifts by about
  // b t^2 / 2 over them (b the accelerometer bias error, a few mm/s^2 once estimated): centimetres
  // at worst, where a filter that lost track would drift without bound.
  EXPECT_LT(drop.max_pos_err, 0.025);
  EXPECT_LT(Rms(drop.pos_err2), 0.004);
  // The filter knows it is blind: the position covariance grows during occlusions.
  double max_tr = 0.0, min_tr = 1e9;
  for (double v : drop.trace_pp) {
    max_tr = testing::MaxOrNaN(max_tr, v);
    min_tr = testing::MinOrNaN(min_tr, v);
  }
  EXPECT_GT(max_tr, 10.0 * min_tr);
}

// A one-second occlusion at t = 10 s: the filter dead-reckons on the IMU, then re-converges.
TEST(EstimationTest, RecoversFromOneSecondOcclusion) {
  const MocapConfig mc = LabMocap(0.001, 0.015);
  MocapModel mocap(mc, 5, 6);
  ImuModel imu(ImuConfig{}, kG, 7);
  MocapImuEkf ekf(MocapImuEkf::Tuning(mc, ImuConfig{}, Ekf()), kG);
  const RigidBodyState t0 = Truth(0.0);
  ekf.Initialize(0.0, t0.position_m, t0.velocity_mps, t0.attitude);
  double worst_during = 0.0, worst_after = 0.0, tr_before = 0.0, tr_end = 0.0;
  for (int k = 0; k <= 15000; ++k) {
    const double t = k * kPhysicsDt;
    const RigidBodyState truth = Truth(t);
    mocap.Observe(t, truth);
    imu.Observe(t, truth);
    if (k % kStepsPerTick != 0) continue;
    std::vector<MocapFrame> frames;
    MocapFrame f;
    while (mocap.PopAvailable(t, &f)) {
      if (f.t_s < 10.0 || f.t_s >= 11.0) frames.push_back(f);
    }
    ImuSample s;
    if (!imu.Sample(t, truth, &s)) continue;
    const RigidBodyState e = ekf.Step(s, frames.data(), static_cast<int>(frames.size()));
    const double err = (e.position_m - truth.position_m).norm();
    const double tr = ekf.translation_covariance().block<3, 3>(0, 0).trace();
    if (std::fabs(t - 9.9) < 1e-9) tr_before = tr;
    if (std::fabs(t - 11.0) < 1e-9) tr_end = tr;
    if (t >= 10.0 && t < 11.1) worst_during = testing::MaxOrNaN(worst_during, err);
    if (t >= 11.6) worst_after = testing::MaxOrNaN(worst_after, err);
  }
  std::printf("1 s occlusion: worst position error %.2f mm during, %.2f mm from 0.5 s after\n",
              1e3 * worst_during, 1e3 * worst_after);
  EXPECT_LT(worst_during, 0.01);   // b t^2 / 2 with b of a few mm/s^2: millimetres
  EXPECT_LT(worst_after, 0.002);   // back to the clean error (0.6 mm RMS) within half a second
  EXPECT_GT(tr_end, 20.0 * tr_before);
}

TEST(EstimationTest, OcclusionModelMatchesItsStationaryLaw) {
  MocapConfig mc = LabMocap(0.0, 0.0);
  mc.rate_hz = 1000;
  mc.dropout_prob = 0.05;
  mc.dropout_burst_frames = 4;
  MocapModel m(mc, 1, 2);
  int runs = 0;
  bool prev_lost = false;
  long lost = 0;
  const int n = 400000;
  for (int k = 0; k < n; ++k) {
    const long before = m.frames_dropped();
    m.Observe(k * 0.001, Truth(0));
    const bool now_lost = m.frames_dropped() > before;
    lost += now_lost;
    runs += now_lost && !prev_lost;
    prev_lost = now_lost;
    MocapFrame f;
    while (m.PopAvailable(k * 0.001, &f)) {
    }
  }
  EXPECT_EQ(m.frames_captured(), n);
  // Fraction p = 0.05 and mean run length L = 4: standard errors ~0.0008 and ~0.05.
  EXPECT_NEAR(static_cast<double>(lost) / n, 0.05, 0.004);
  EXPECT_NEAR(static_cast<double>(lost) / runs, 4.0, 0.25);
}

// A 240 Hz system on the 1 kHz physics clock: every frame instant k / 240 s yields one frame,
// captured at the first physics step at or after it, and the filter gains from the extra frames.
TEST(EstimationTest, MocapAt240HzOnThe1kHzClock) {
  MocapConfig mc = LabMocap(0.001, 0.0);
  mc.rate_hz = 240;
  MocapModel m(mc, 1, 2);
  std::vector<double> stamps;
  for (int k = 0; k < 2000; ++k) {
    m.Observe(k * kPhysicsDt, Truth(k * kPhysicsDt));
    MocapFrame f;
    while (m.PopAvailable(k * kPhysicsDt, &f)) stamps.push_back(f.t_s);
  }
  ASSERT_EQ(stamps.size(), 480u);  // 2 s at 240 Hz (instants 0 .. 479 / 240 s)
  for (size_t i = 0; i < stamps.size(); ++i) {
    const double instant = i / 240.0;
    EXPECT_GE(stamps[i], instant - 1e-9);
    EXPECT_LT(stamps[i], instant + kPhysicsDt);
  }
  mc.latency_s = 0.015;
  MocapConfig slow = mc;
  slow.rate_hz = 100;
  const double e240 = Rms(Fly(mc, ImuConfig{}, Ekf(), 3, 20.0).pos_err2);
  const double e100 = Rms(Fly(slow, ImuConfig{}, Ekf(), 3, 20.0).pos_err2);
  std::printf("position RMS at 1 mm noise: %.2f mm at 240 Hz, %.2f mm at 100 Hz\n", 1e3 * e240, 1e3 * e100);
  EXPECT_LT(e240, e100);
}

// The figures of the README: the estimate's error against the truth at 1 mm mocap noise (100 Hz,
// 15 ms latency, MPU-6000 IMU), EKF against the old differencing + low-pass path.
TEST(EstimationTest, ErrorAtOneMillimetreNoise) {
  const MocapConfig mc = LabMocap(0.001, 0.015);
  const FlightRun ekf = Fly(mc, ImuConfig{}, Ekf(), 21, 30.0);
  EstimatorConfig old;
  old.type = EstimatorConfig::Type::kLowpass;
  const FlightRun lp = Fly(mc, ImuConfig{}, old, 21, 30.0);
  const double pe = Rms(ekf.pos_err2), ve = Rms(ekf.vel_err2), pl = Rms(lp.pos_err2), vl = Rms(lp.vel_err2);
  std::printf("1 mm noise, 15 ms latency: EKF position %.2f mm, velocity %.1f mm/s; "
              "differencing + low-pass position %.2f mm, velocity %.1f mm/s (3-D RMS)\n",
              1e3 * pe, 1e3 * ve, 1e3 * pl, 1e3 * vl);
  RecordProperty("ekf_position_rms_mm", std::to_string(1e3 * pe));
  RecordProperty("ekf_velocity_rms_mmps", std::to_string(1e3 * ve));
  // Raw frames have 1.73 mm 3-D RMS noise; the filter averages them (below the raw noise) and
  // removes the lag, which the old path cannot (|v| * 15 ms ~ 5 mm).
  EXPECT_LT(pe, 0.00173);
  EXPECT_LT(pe, 0.5 * pl);
  EXPECT_LT(ve, 0.5 * vl);
  EXPECT_LT(ve, 0.006);  // measured 3.6 mm/s (fixed seed; the README's figure): 1.7x
}


// The IMU's white noise, biases off: each 200 Hz sample's gyro and accelerometer error is normal
// with the std the noise density gives over the sample interval, N / sqrt(dt) (MPU-6000
// datasheet densities, src/estimation/imu.h), and white (chi-square bounds, tests/normal_sample.h).
TEST(ImuTest, WhiteNoiseHasTheDensitysStdPerSample) {
  ImuConfig c;
  c.gyro_bias_random_walk = c.accel_bias_random_walk = 0.0;
  c.gyro_bias_init_radps = c.accel_bias_init_mps2 = 0.0;
  ImuModel imu(c, kG, 21);
  RigidBodyState truth;  // level, at rest, turning about a fixed axis
  truth.body_rate_radps = {0.1, -0.3, 0.5};
  std::vector<Eigen::Vector3d> gyro, accel;
  for (int k = 0; k <= 5 * 20000; ++k) {
    const double t = k * kPhysicsDt;
    imu.Observe(t, truth);
    ImuSample s;
    if (k % kStepsPerTick == 0 && imu.Sample(t, truth, &s)) {
      gyro.push_back(s.rate_radps - truth.body_rate_radps);
      accel.push_back(s.specific_force_mps2 - Eigen::Vector3d(0, 0, kG));  // at rest: +g up
    }
  }
  ASSERT_EQ(gyro.size(), 20000u);
  const double dt = kStepsPerTick * kPhysicsDt;
  testing::ExpectNormalWithSigma(gyro, c.gyro_noise_density / std::sqrt(dt));
  testing::ExpectNormalWithSigma(accel, c.accel_noise_density / std::sqrt(dt));
  testing::ExpectWhite(gyro);
  testing::ExpectWhite(accel);
}

}  // namespace
}  // namespace tacsim
