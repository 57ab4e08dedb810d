#include "src/sysid/lti.h"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>
#include <random>

#include "src/yaml/yaml_reader.h"

namespace tacsim::sysid {
namespace {

TransferFunction Tf(std::vector<double> num, std::vector<double> den) {
  return {Eigen::Map<Eigen::VectorXd>(num.data(), num.size()),
          Eigen::Map<Eigen::VectorXd>(den.data(), den.size())};
}

// Max |a - b| after left-padding the shorter coefficient vector with zeros.
double CoeffDiff(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const int n = std::max(a.size(), b.size());
  Eigen::VectorXd pa = Eigen::VectorXd::Zero(n), pb = Eigen::VectorXd::Zero(n);
  pa.tail(a.size()) = a;
  pb.tail(b.size()) = b;
  return (pa - pb).cwiseAbs().maxCoeff();
}

// One RK4 sample of x' = A x + B u over ts with u held: an integrator independent of expm.
Eigen::VectorXd Rk4Hold(const StateSpace& ss, Eigen::VectorXd x, double u, double ts, int steps) {
  const double h = ts / steps;
  auto f = [&](const Eigen::VectorXd& s) -> Eigen::VectorXd { return ss.a * s + ss.b * u; };
  for (int i = 0; i < steps; ++i) {
    const Eigen::VectorXd k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2),
                          k4 = f(x + h * k3);
    x += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return x;
}

TEST(LtiTest, PolynomialsFromRootsAndMatrices) {
  // (s + 1)(s + 2)(s^2 + 2 s + 5): roots -1, -2, -1 +- 2i.
  Eigen::VectorXcd roots(4);
  roots << -1.0, -2.0, std::complex<double>(-1, 2), std::complex<double>(-1, -2);
  const Eigen::VectorXd p = PolyFromRoots(roots);
  // Expanded by hand: (s^2 + 3 s + 2)(s^2 + 2 s + 5) = s^4 + 5 s^3 + 13 s^2 + 19 s + 10.
  Eigen::VectorXd expect(5);
  expect << 1, 5, 13, 19, 10;
  EXPECT_LT((p - expect).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::VectorXcd r = PolyRoots(expect);
  for (int i = 0; i < 4; ++i) EXPECT_LT(std::abs(PolyEval(expect, r(i))), 1e-9);
  // det(sI - A) of [[1, 2], [3, 4]] = s^2 - 5 s - 2.
  Eigen::Matrix2d a;
  a << 1, 2, 3, 4;
  EXPECT_LT(CoeffDiff(CharPoly(a), Eigen::Vector3d(1, -5, -2)), 1e-12);
}

TEST(LtiTest, RealisationHasTheTransferFunctionAtTestPoints) {
  const TransferFunction tf = Tf({2.0, -1.0, 3.0, 0.5}, {1.0, 4.0, 6.0, 4.0});  // with D = 2
  const StateSpace ss = Realize(tf);
  for (const std::complex<double> p : {std::complex<double>(0.3, 1.1), {-2.0, 0.7}, {5.0, 0.0}}) {
    const Eigen::MatrixXcd resolvent =
        (p * Eigen::MatrixXcd::Identity(3, 3) - ss.a.cast<std::complex<double>>()).inverse();
    const std::complex<double> h_ss =
        (ss.c.cast<std::complex<double>>() * resolvent * ss.b.cast<std::complex<double>>())(0) +
        ss.d;
    const std::complex<double> h_tf = PolyEval(tf.num, p) / PolyEval(tf.den, p);
    EXPECT_LT(std::abs(h_ss - h_tf), 1e-12 * std::abs(h_tf));
  }
  const TransferFunction back = ToTransferFunction(ss);
  EXPECT_LT(CoeffDiff(back.num, tf.num), 1e-12);
  EXPECT_LT(CoeffDiff(back.den, tf.den), 1e-12);
}

TEST(LtiTest, ForwardZohMatchesTheFirstOrderClosedForm) {
  // ZOH of k/(s + a): k (1 - e^{-aT}) / a / (z - e^{-aT}) (Franklin, Powell & Workman, table 4.1).
  const double k = 3.0, a = 0.8, ts = 0.5;
  const TransferFunction d = C2dZoh(Tf({k}, {1.0, a}), ts);
  const double pole = std::exp(-a * ts);
  EXPECT_LT(CoeffDiff(d.den, Eigen::Vector2d(1.0, -pole)), 1e-14);
  EXPECT_LT(CoeffDiff(d.num, Eigen::Vector2d(0.0, k * (1.0 - pole) / a)), 1e-14);
}

TEST(LtiTest, ForwardZohMatchesRk4Integration) {
  // The thesis x model, state-space form, one sample from each unit initial state and input.
  const StateSpace c = Realize(Tf({1.7455}, {1.0, 2.616, 1.7116}));
  const double ts = 0.5;
  const StateSpace d = ZohDiscretize(c, ts);
  for (int j = 0; j < 2; ++j) {
    const Eigen::VectorXd xj = Rk4Hold(c, Eigen::VectorXd::Unit(2, j), 0.0, ts, 2000);
    EXPECT_LT((d.a.col(j) - xj).norm(), 1e-12);
  }
  EXPECT_LT((d.b - Rk4Hold(c, Eigen::VectorXd::Zero(2), 1.0, ts, 2000)).norm(), 1e-12);
}

TEST(LtiTest, InverseZohRoundTripsWithForwardZoh) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> wn(0.2, 4.0), zeta(0.1, 1.5), coeff(-2.0, 2.0);
  const double ts = 0.5;  // natural frequencies stay below pi / ts = 6.3 rad/s (no aliasing)
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 1 + trial % 4;
    Eigen::VectorXcd poles(n);
    for (int i = 0; i < n;) {
      const double w = wn(rng), z = zeta(rng);
      if (z < 1.0 && i + 1 < n) {
        const std::complex<double> p(-z * w, w * std::sqrt(1 - z * z));
        poles(i++) = p;
        poles(i++) = std::conj(p);
      } else {
        poles(i++) = -z * w;
      }
    }
    TransferFunction c{Eigen::VectorXd(n), PolyFromRoots(poles)};
    for (int i = 0; i < n; ++i) c.num(i) = coeff(rng);
    const TransferFunction d = C2dZoh(c, ts);
    const TransferFunction back = D2cZoh(d, ts);
    EXPECT_LT(CoeffDiff(back.den, c.den), 1e-9) << "trial " << trial;
    EXPECT_LT(CoeffDiff(back.num, c.num), 1e-9) << "trial " << trial;
    // And the other way round: d2c then c2d reproduces the discrete model.
    const TransferFunction again = C2dZoh(back, ts);
    EXPECT_LT(CoeffDiff(again.den, d.den), 1e-9) << "trial " << trial;
    EXPECT_LT(CoeffDiff(again.num, d.num), 1e-9) << "trial " << trial;
  }
}

TEST(LtiTest, InverseZohRejectsPolesWithoutContinuousEquivalent) {
  // z = -0.5: the sampled response alternates in sign; no real continuous system produces it.
  EXPECT_THROW(D2cZoh(Tf({0.0, 1.0}, {1.0, 0.5}), 0.5), InputError);
  // z = 0 (pure delay): log undefined.
  EXPECT_THROW(D2cZoh(Tf({0.0, 0.0, 1.0}, {1.0, -0.5, 0.0}), 0.5), InputError);
}

TEST(LtiTest, PolesNaturalFrequencyAndDampingOfTheThesisModels) {
  // Thesis eq. 3.14: s^2 + 1.1384 s + 0.4973 -> wn = sqrt(0.4973), zeta = 1.1384 / (2 wn).
  const auto y = ContinuousPoles(Tf({0.4973}, {1.0, 1.1384, 0.4973}));
  ASSERT_EQ(y.size(), 2u);
  for (const auto& p : y) {
    EXPECT_NEAR(p.wn_radps, std::sqrt(0.4973), 1e-12);
    EXPECT_NEAR(p.zeta, 1.1384 / (2 * std::sqrt(0.4973)), 1e-12);
  }
  EXPECT_NEAR(DcGainContinuous(Tf({0.4973}, {1.0, 1.1384, 0.4973})), 1.0, 1e-15);
  // Discrete DC gain: H(1) = 0.5 / (1 - 0.5) = 1.
  EXPECT_NEAR(DcGainDiscrete(Tf({0.0, 0.5}, {1.0, -0.5})), 1.0, 1e-15);
}

}  // namespace
}  // namespace tacsim::sysid
