#include "src/sysid/identify.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "src/yaml/yaml_reader.h"
#include "src/sysid/output_error.h"
#include "src/sysid/signals.h"

namespace tacsim::sysid {
namespace {

// Samples y(k) = x(k ts) of the continuous system den(d/dt) x = num(d/dt) u for u held over each
// sample, by RK4 with `sub` sub-steps per sample on the controllable canonical form (written out
// here: independent of the library's realisation and matrix exponential). num is b0 (no zeros).
std::vector<double> SimulateContinuous(const Eigen::VectorXd& den, double b0,
                                       const std::vector<double>& u, double ts, int sub = 200) {
  const int n = static_cast<int>(den.size()) - 1;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);  // x(0) = y, x(i) = i-th derivative of y / b0
  auto f = [&](const Eigen::VectorXd& s, double uk) {
    Eigen::VectorXd ds(n);
    for (int i = 0; i + 1 < n; ++i) ds(i) = s(i + 1);
    double top = b0 * uk;
    for (int i = 0; i < n; ++i) top -= den(n - i) * s(i);
    ds(n - 1) = top;
    return ds;
  };
  std::vector<double> y(u.size());
  const double h = ts / sub;
  for (size_t k = 0; k < u.size(); ++k) {
    y[k] = x(0);
    for (int i = 0; i < sub; ++i) {
      const Eigen::VectorXd k1 = f(x, u[k]), k2 = f(x + 0.5 * h * k1, u[k]),
                            k3 = f(x + 0.5 * h * k2, u[k]), k4 = f(x + h * k3, u[k]);
      x += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
  }
  return y;
}

std::vector<double> Steps(double ts, int count) {
  StepSpec spec;
  spec.amplitude = 1.0;
  spec.hold_s = 15.0;
  spec.count = count;
  spec.lead_in_s = 2.0;
  return StepSequence(spec).Sample(ts);
}

struct ThesisCase {
  AxisModel model;
  double ts_s;
  FitMethod method;
};

void PrintTo(const ThesisCase& c, std::ostream* os) {
  *os << c.model.b << "/(s^2+" << c.model.a1 << "s+" << c.model.a0 << ") Ts " << c.ts_s;
}

class ThesisModelTest : public ::testing::TestWithParam<ThesisCase> {};

TEST_P(ThesisModelTest, DiscretizedThesisModelIsReidentified) {
  const auto [truth, ts, method] = GetParam();
  const Eigen::Vector3d den(1.0, truth.a1, truth.a0);
  const std::vector<double> u_est = Steps(ts, 4), u_val = Steps(ts, 3);
  const IoData est{u_est, SimulateContinuous(den, truth.b, u_est, ts), ts};
  const IoData val{u_val, SimulateContinuous(den, truth.b, u_val, ts), ts};
  IdentifyOptions options;
  options.method = method;
  const AxisIdentification id = IdentifyAxis({est}, val, options);
  ASSERT_TRUE(id.has_thesis_form);
  EXPECT_NEAR(id.thesis_form.b, truth.b, 1e-6);
  EXPECT_NEAR(id.thesis_form.a1, truth.a1, 1e-6);
  EXPECT_NEAR(id.thesis_form.a0, truth.a0, 1e-6);
  EXPECT_NEAR(id.arx_continuous.num(1), 0.0, 1e-6);  // no s-term in the numerator
  EXPECT_NEAR(id.numerator_s_term_s, 0.0, 1e-6);
  EXPECT_NEAR(id.wn_radps, std::sqrt(truth.a0), 1e-6);
  EXPECT_NEAR(id.zeta, truth.a1 / (2 * std::sqrt(truth.a0)), 1e-6);
  EXPECT_NEAR(id.dc_gain, truth.b / truth.a0, 1e-6);
  EXPECT_GT(id.fit_pct, 99.999);
  EXPECT_GT(id.arx_fit_pct, 99.999);
  EXPECT_FALSE(id.poor_fit);
  // The discrete model is the exact ZOH equivalent of the truth.
  const ArxModel exact = DiscretizeAxisModel(truth, ts);
  EXPECT_LT((id.arx.model.a - exact.a).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((id.arx.model.b - exact.b).cwiseAbs().maxCoeff(), 1e-8);
}

// Thesis eq. 3.13 (x) and 3.14 (y) at the thesis' 0.5 s and at 0.1 s, both methods.
constexpr AxisModel kThesisX{1.7455, 2.616, 1.7116};
constexpr AxisModel kThesisY{0.4973, 1.1384, 0.4973};
INSTANTIATE_TEST_SUITE_P(
    Thesis, ThesisModelTest,
    ::testing::Values(ThesisCase{kThesisX, 0.5, FitMethod::kArx},
                      ThesisCase{kThesisY, 0.5, FitMethod::kArx},
                      ThesisCase{kThesisX, 0.1, FitMethod::kArx},
                      ThesisCase{kThesisY, 0.1, FitMethod::kArx},
                      ThesisCase{kThesisX, 0.5, FitMethod::kOutputError},
                      ThesisCase{kThesisY, 0.1, FitMethod::kOutputError}),
    [](const ::testing::TestParamInfo<ThesisCase>& info) {
      const ThesisCase& c = info.param;
      return std::string(c.model.b == kThesisX.b ? "x" : "y") + "_ts" +
             std::to_string(static_cast<int>(std::lround(c.ts_s * 1000))) + "ms_" +
             (c.method == FitMethod::kArx ? "arx" : "oe");
    });

TEST(IdentifyTest, OutputErrorRemovesTheMeasurementNoiseBiasOfArx) {
  // 5 mm white position noise (seeded) on 1 m steps sampled at 0.1 s: the equation-error ARX
  // estimate is biased far beyond 10 % (measured: y a0 0.50 -> 7.5), the output-error fit is not.
  const double ts = 0.1, sigma_m = 0.005;
  for (const AxisModel& truth : {kThesisX, kThesisY}) {
    const Eigen::Vector3d den(1.0, truth.a1, truth.a0);
    const std::vector<double> u_est = Steps(ts, 4), u_val = Steps(ts, 3);
    IoData est{u_est, SimulateContinuous(den, truth.b, u_est, ts), ts};
    const IoData val{u_val, SimulateContinuous(den, truth.b, u_val, ts), ts};  // noise-free
    std::mt19937_64 rng(17);
    std::normal_distribution<double> noise(0.0, sigma_m);
    for (double& y : est.y) y += noise(rng);
    IdentifyOptions arx_options, oe_options;
    oe_options.method = FitMethod::kOutputError;
    const AxisIdentification arx = IdentifyAxis({est}, val, arx_options);
    const AxisIdentification oe = IdentifyAxis({est}, val, oe_options);
    EXPECT_GT(std::abs(arx.thesis_form.a0 / truth.a0 - 1.0), 0.1);
    ASSERT_TRUE(oe.has_thesis_form);
    EXPECT_NEAR(oe.thesis_form.b / truth.b, 1.0, 0.03);
    EXPECT_NEAR(oe.thesis_form.a1 / truth.a1, 1.0, 0.03);
    EXPECT_NEAR(oe.thesis_form.a0 / truth.a0, 1.0, 0.03);
    EXPECT_GT(oe.fit_pct, 99.0);
    EXPECT_GT(oe.fit_pct, arx.fit_pct);
  }
}

TEST(IdentifyTest, MismatchedModelOrderIsReportedAsAPoorFit) {
  // Third order: the thesis y model (wn 0.71 rad/s) times a slow lag 1/(5 s + 1).
  // den = (s^2 + 1.1384 s + 0.4973)(s + 0.2), gain 0.4973 * 0.2 (DC gain 1).
  const Eigen::Vector4d den(1.0, 1.1384 + 0.2, 0.4973 + 0.2 * 1.1384, 0.2 * 0.4973);
  const double b0 = 0.2 * 0.4973, ts = 0.5;
  const std::vector<double> u_est = Steps(ts, 8), u_val = Steps(ts, 4);
  const IoData est{u_est, SimulateContinuous(den, b0, u_est, ts), ts};
  const IoData val{u_val, SimulateContinuous(den, b0, u_val, ts), ts};

  IdentifyOptions first;
  first.order = ArxOrder{1, 1, 1};
  const AxisIdentification low = IdentifyAxis({est}, val, first);
  EXPECT_FALSE(low.has_thesis_form);
  EXPECT_LT(low.fit_pct, 90.0);
  EXPECT_TRUE(low.poor_fit);

  IdentifyOptions third;
  third.order = ArxOrder{3, 3, 1};
  const AxisIdentification right = IdentifyAxis({est}, val, third);
  EXPECT_GT(right.fit_pct, 99.99);
  EXPECT_FALSE(right.poor_fit);
  ASSERT_EQ(right.poles.size(), 3u);
  EXPECT_NEAR(right.poles[0].pole.real(), -0.2, 1e-6);  // the slow pole, found
  EXPECT_NEAR(right.dc_gain, 1.0, 1e-6);
  std::printf("fit order 1: %.2f %%, order 3: %.4f %%\n", low.fit_pct, right.fit_pct);
}

TEST(IdentifyTest, OutputErrorConvergesFromAPoorStart) {
  // Noise-free thesis y data; start from 1 / (s + 1)^2 (wn 1, zeta 1, DC gain 1).
  const double ts = 0.5;
  const std::vector<double> u = Steps(ts, 4);
  const IoData data{u, SimulateContinuous(Eigen::Vector3d(1.0, 1.1384, 0.4973), 0.4973, u, ts), ts};
  const TransferFunction start{Eigen::VectorXd::Constant(1, 1.0), Eigen::Vector3d(1.0, 2.0, 1.0)};
  const OutputErrorFit oe = FitOutputError({data}, start);
  EXPECT_TRUE(oe.converged);
  EXPECT_NEAR(oe.model.num(0), 0.4973, 1e-7);
  EXPECT_NEAR(oe.model.den(1), 1.1384, 1e-7);
  EXPECT_NEAR(oe.model.den(2), 0.4973, 1e-7);
  EXPECT_LT(oe.residual_rms, 1e-8);
  // An unstable start is refused.
  EXPECT_THROW(FitOutputError({data}, {start.num, Eigen::Vector3d(1.0, -1.0, 1.0)}), InputError);
}

}  // namespace
}  // namespace tacsim::sysid
