#include "src/sysid/arx.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "src/yaml/yaml_reader.h"
#include "src/sysid/signals.h"

namespace tacsim::sysid {
namespace {

constexpr double kTs = 0.5;  // [s]

// A known ARX(2,2,1): y(k) = 1.5 y(k-1) - 0.7 y(k-2) + 1.0 u(k-1) + 0.5 u(k-2) + e(k),
// poles 0.75 +- 0.37i (|z| = 0.84), written out by hand (independent of SimulateArx).
std::vector<double> KnownArx(const std::vector<double>& u, const std::vector<double>& e,
                             double y_init = 0.0) {
  std::vector<double> y(u.size(), y_init);
  for (size_t k = 2; k < u.size(); ++k) {
    y[k] = 1.5 * y[k - 1] - 0.7 * y[k - 2] + 1.0 * u[k - 1] + 0.5 * u[k - 2] + e[k];
  }
  return y;
}

std::vector<double> PrbsInput(uint64_t seed, int bits) {
  PrbsSpec spec;
  spec.amplitude = 1.0;
  spec.bit_s = 2.0;
  spec.bits = bits;
  spec.seed = seed;
  return Prbs(spec).Sample(kTs);
}

std::vector<double> Gaussian(size_t n, double sigma, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, sigma);
  std::vector<double> out(n);
  for (double& v : out) v = g(rng);
  return out;
}

TEST(ArxTest, RecoversNoiseFreeCoefficients) {
  const std::vector<double> u = PrbsInput(7, 100);
  const IoData data{u, KnownArx(u, std::vector<double>(u.size(), 0.0)), kTs};
  const ArxFit fit = FitArx(data, ArxOrder{2, 2, 1});
  EXPECT_EQ(fit.rank, 4);
  EXPECT_NEAR(fit.model.a(0), -1.5, 1e-9);
  EXPECT_NEAR(fit.model.a(1), 0.7, 1e-9);
  EXPECT_NEAR(fit.model.b(0), 1.0, 1e-9);
  EXPECT_NEAR(fit.model.b(1), 0.5, 1e-9);
  EXPECT_LT(fit.residual_rms, 1e-10);
  // The simulated response reproduces the data: fit 100 %.
  EXPECT_NEAR(FitPercent(data.y, SimulateArx(fit.model, u, data.y), 2), 100.0, 1e-7);
}

TEST(ArxTest, RecoversOtherOrdersAndDelays) {
  // y(k) = 0.9 y(k-1) - 0.2 y(k-2) + 0.05 y(k-3) + 0.3 u(k-2) - 0.1 u(k-3): na 3, nb 2, nk 2.
  const std::vector<double> u = PrbsInput(3, 120);
  std::vector<double> y(u.size(), 0.0);
  for (size_t k = 3; k < u.size(); ++k) {
    y[k] = 0.9 * y[k - 1] - 0.2 * y[k - 2] + 0.05 * y[k - 3] + 0.3 * u[k - 2] - 0.1 * u[k - 3];
  }
  const ArxFit fit = FitArx(IoData{u, y, kTs}, ArxOrder{3, 2, 2});
  const Eigen::VectorXd a_expect = Eigen::Vector3d(-0.9, 0.2, -0.05);
  EXPECT_LT((fit.model.a - a_expect).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((fit.model.b - Eigen::Vector2d(0.3, -0.1)).cwiseAbs().maxCoeff(), 1e-9);
  // Discrete TF: z^-2 (0.3 - 0.1 z^-1) / A(z^-1) -> (0.3 z - 0.1) / (z^3 - 0.9 z^2 + 0.2 z - 0.05).
  const TransferFunction tf = fit.model.ToDiscreteTf();
  EXPECT_NEAR(tf.num(2), 0.3, 1e-9);
  EXPECT_NEAR(tf.num(3), -0.1, 1e-9);
  EXPECT_EQ(tf.num(0), 0.0);
  EXPECT_EQ(tf.num(1), 0.0);
  const ArxModel back = ArxModel::FromDiscreteTf(tf, 2, kTs);
  EXPECT_EQ(back.order.na, 3);
  EXPECT_EQ(back.order.nk, 2);
  // FromDiscreteTf gives nb = n + 1 - nk = 2.
  EXPECT_LT((back.b - fit.model.b).norm(), 1e-15);
}

TEST(ArxTest, MultipleRecordsDoNotStraddleTheJoin) {
  // Two records, the second starting from y = 3 at rest; concatenating them would create false
  // equations at the join, fitting them as separate records must stay exact.
  const std::vector<double> u1 = PrbsInput(1, 40), u2 = PrbsInput(2, 40);
  const std::vector<double> y1 = KnownArx(u1, std::vector<double>(u1.size(), 0.0));
  const std::vector<double> y2 = KnownArx(u2, std::vector<double>(u2.size(), 0.0), 3.0);
  const ArxFit fit = FitArx(std::vector<IoData>{{u1, y1, kTs}, {u2, y2, kTs}}, ArxOrder{});
  EXPECT_EQ(fit.num_equations, static_cast<int>(u1.size() + u2.size()) - 4);
  EXPECT_NEAR(fit.model.a(0), -1.5, 1e-9);
  EXPECT_NEAR(fit.model.b(1), 0.5, 1e-9);
  // The same data glued into one record does not fit exactly (the test can fail).
  std::vector<double> u = u1, y = y1;
  u.insert(u.end(), u2.begin(), u2.end());
  y.insert(y.end(), y2.begin(), y2.end());
  EXPECT_GT(FitArx(IoData{u, y, kTs}, ArxOrder{}).residual_rms, 1e-3);
}

TEST(ArxTest, EquationErrorNoiseStaysWithinTheReportedStandardErrors) {
  // With white equation error e(k) the least-squares estimate is consistent and its covariance
  // is sigma^2 (Phi'Phi)^-1 (Ljung 1999, thm. 9.1 / eq. 9.18). Check the reported standard
  // errors against the Monte-Carlo spread over 200 seeded runs.
  const std::vector<double> u = PrbsInput(11, 200);
  const Eigen::Vector4d truth(-1.5, 0.7, 1.0, 0.5);
  constexpr int kRuns = 200;
  Eigen::MatrixXd est(kRuns, 4);
  Eigen::Vector4d reported_std = Eigen::Vector4d::Zero();
  for (int r = 0; r < kRuns; ++r) {
    const std::vector<double> y = KnownArx(u, Gaussian(u.size(), 0.02, 1000 + r));
    const ArxFit fit = FitArx(IoData{u, y, kTs}, ArxOrder{});
    est.row(r) << fit.model.a.transpose(), fit.model.b.transpose();
    reported_std += fit.param_std / kRuns;
  }
  const Eigen::RowVector4d mean = est.colwise().mean();
  for (int i = 0; i < 4; ++i) {
    const double spread = std::sqrt((est.col(i).array() - mean(i)).square().sum() / (kRuns - 1));
    EXPECT_NEAR(spread / reported_std(i), 1.0, 0.2) << "parameter " << i;
    // Unbiased: the mean is within 4 standard errors of the mean.
    EXPECT_LT(std::abs(mean(i) - truth(i)), 4.0 * spread / std::sqrt(kRuns)) << "parameter " << i;
  }
}

TEST(ArxTest, MeasurementNoiseGivesAStatedSmallBias) {
  // Output (measurement) noise v(k) is not an equation error: the ARX estimate is biased
  // (Ljung 1999, sec. 8.4). With noise sigma 0.05 on an output of standard deviation ~4
  // (unit-amplitude PRBS, seed 5, 800 samples) the coefficients stay within 0.01 of the truth
  // (measured: worst 0.006) and the simulated fit against the noise-free output above 99.5 %.
  const std::vector<double> u = PrbsInput(5, 200);
  const std::vector<double> clean = KnownArx(u, std::vector<double>(u.size(), 0.0));
  std::vector<double> noisy = clean;
  const std::vector<double> v = Gaussian(u.size(), 0.05, 5);
  for (size_t k = 0; k < noisy.size(); ++k) noisy[k] += v[k];
  const ArxFit fit = FitArx(IoData{u, noisy, kTs}, ArxOrder{});
  EXPECT_NEAR(fit.model.a(0), -1.5, 0.01);
  EXPECT_NEAR(fit.model.a(1), 0.7, 0.01);
  EXPECT_NEAR(fit.model.b(0), 1.0, 0.01);
  EXPECT_NEAR(fit.model.b(1), 0.5, 0.01);
  EXPECT_GT(FitPercent(clean, SimulateArx(fit.model, u, clean), 2), 99.5);
}

TEST(ArxTest, ConstantInputIsNotPersistentlyExciting) {
  const std::vector<double> u(100, 1.0);
  const std::vector<double> y(100, 2.0);
  EXPECT_THROW(FitArx(IoData{u, y, kTs}, ArxOrder{}), InputError);
  EXPECT_THROW(FitArx(IoData{{1.0, 2.0}, {1.0, 2.0}, kTs}, ArxOrder{}), InputError);  // too short
  EXPECT_THROW(FitArx(IoData{{1.0, 2.0}, {1.0}, kTs}, ArxOrder{}), InputError);       // lengths
}

TEST(ArxTest, FitPercentIsTheNormalisedRmse) {
  // y = [0, 2] mean 1, ||y - mean|| = sqrt(2); yhat = [0, 1]: ||y - yhat|| = 1.
  const std::vector<double> y = {0.0, 2.0};
  EXPECT_NEAR(FitPercent(y, Eigen::Vector2d(0.0, 1.0), 0), 100.0 * (1.0 - 1.0 / std::sqrt(2.0)),
              1e-12);
  EXPECT_NEAR(FitPercent(y, Eigen::Vector2d(1.0, 1.0), 0), 0.0, 1e-12);  // the mean: 0 %
  EXPECT_NEAR(FitPercent(y, Eigen::Vector2d(0.0, 2.0), 0), 100.0, 1e-12);
}

}  // namespace
}  // namespace tacsim::sysid
