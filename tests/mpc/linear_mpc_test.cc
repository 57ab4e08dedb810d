// LinearMpc against independent answers: batch least squares over a simulated prediction, the
// discrete LQR gain from an independently iterated Riccati equation, analytic ZOH, closed-loop
// properties (bounds held, offsets removed, soft output bounds) and config validation.
#include "src/mpc/linear_mpc.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <random>

#include "src/yaml/yaml_reader.h"
#include "src/mpc/linear_model.h"
#include "src/mpc/mpc_config.h"

namespace tacsim::mpc {
namespace {

// The inputs u(k+l), l = 0..p-1, produced by moves du_j at samples s_j (held in between).
std::vector<Eigen::VectorXd> InputSequence(const Eigen::VectorXd& u_prev,
                                           const std::vector<Eigen::VectorXd>& moves,
                                           const std::vector<int>& move_step, int p) {
  std::vector<Eigen::VectorXd> u(p);
  Eigen::VectorXd cur = u_prev;
  for (int l = 0; l < p; ++l) {
    for (size_t j = 0; j < moves.size(); ++j) {
      if (move_step[j] == l) cur += moves[j];
    }
    u[l] = cur;
  }
  return u;
}

// Simulates the discrete model: outputs y(k+1..k+p), stacked.
Eigen::VectorXd Simulate(const DiscreteModel& m, Eigen::VectorXd x,
                         const std::vector<Eigen::VectorXd>& u, const Eigen::MatrixXd& v) {
  const int p = static_cast<int>(u.size());
  Eigen::VectorXd y(p * m.c.rows());
  for (int l = 0; l < p; ++l) {
    x = m.a * x + m.b * u[l] + (m.bd.cols() ? Eigen::VectorXd(m.bd * v.col(l)) : Eigen::VectorXd::Zero(x.size()));
    y.segment(l * m.c.rows(), m.c.rows()) = m.c * x;
  }
  return y;
}

DiscreteModel RandomModel(std::mt19937_64& rng, int nx, int nu, int ny, int nd) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ContinuousModel c;
  c.a = Eigen::MatrixXd::NullaryExpr(nx, nx, [&] { return u(rng); });
  c.b = Eigen::MatrixXd::NullaryExpr(nx, nu, [&] { return u(rng); });
  c.c = Eigen::MatrixXd::NullaryExpr(ny, nx, [&] { return u(rng); });
  c.bd = Eigen::MatrixXd::NullaryExpr(nx, nd, [&] { return u(rng); });
  return DiscretizeZoh(c, 0.3);
}

// One double integrator with y = position.
ContinuousModel DoubleIntegrator() {
  ContinuousModel c = DoubleIntegrators(1);
  c.c = Eigen::RowVector2d(1, 0);
  return c;
}

Eigen::VectorXd V(std::initializer_list<double> v) {
  Eigen::VectorXd out(v.size());
  int i = 0;
  for (double x : v) out(i++) = x;
  return out;
}

TEST(DiscretizeZohTest, MatchesAnalyticDoubleIntegratorAndFirstOrderLag) {
  const double ts = 0.5;
  ContinuousModel c;
  c.a = (Eigen::Matrix2d() << 0, 1, 0, 0).finished();
  c.b = Eigen::Vector2d(0, 1);
  c.c = Eigen::RowVector2d(1, 0);
  c.bd = Eigen::Vector2d(1, 0);  // a velocity disturbance input
  const DiscreteModel d = DiscretizeZoh(c, ts);
  // x = [p, v]: Ad = [1 T; 0 1], Bd = [T^2/2; T]; the disturbance [1; 0] integrates to [T; 0].
  EXPECT_NEAR((d.a - (Eigen::Matrix2d() << 1, ts, 0, 1).finished()).norm(), 0.0, 1e-14);
  EXPECT_NEAR((d.b - Eigen::Vector2d(ts * ts / 2, ts)).norm(), 0.0, 1e-14);
  EXPECT_NEAR((d.bd - Eigen::Vector2d(ts, 0)).norm(), 0.0, 1e-14);
  // x_dot = -2 x + 3 u: Ad = e^{-2T}, Bd = 3 (1 - e^{-2T}) / 2.
  ContinuousModel lag;
  lag.a = Eigen::MatrixXd::Constant(1, 1, -2.0);
  lag.b = Eigen::MatrixXd::Constant(1, 1, 3.0);
  lag.c = Eigen::MatrixXd::Identity(1, 1);
  const DiscreteModel dl = DiscretizeZoh(lag, ts);
  EXPECT_NEAR(dl.a(0, 0), std::exp(-2 * ts), 1e-14);
  EXPECT_NEAR(dl.b(0, 0), 1.5 * (1 - std::exp(-2 * ts)), 1e-14);
  EXPECT_EQ(dl.nd(), 0);
  EXPECT_THROW(DiscretizeZoh(lag, 0.0), InputError);
  lag.b = Eigen::MatrixXd::Zero(2, 1);
  EXPECT_THROW(DiscretizeZoh(lag, ts), InputError);
  // The helper's two-axis model discretizes to two independent copies of the above.
  const DiscreteModel two = DiscretizeZoh(DoubleIntegrators(2), ts);
  Eigen::Matrix4d a2 = Eigen::Matrix4d::Identity();
  a2(0, 2) = a2(1, 3) = ts;
  Eigen::Matrix<double, 4, 2> b2 = Eigen::Matrix<double, 4, 2>::Zero();
  b2(0, 0) = b2(1, 1) = ts * ts / 2;
  b2(2, 0) = b2(3, 1) = ts;
  EXPECT_NEAR((two.a - a2).norm(), 0.0, 1e-14);
  EXPECT_NEAR((two.b - b2).norm(), 0.0, 1e-14);
}

// The unconstrained MPC move equals the batch least-squares solution over a prediction built by
// simulating the model (one simulation per move direction), solved with Householder QR.
TEST(LinearMpcTest, UnconstrainedEqualsBatchLeastSquares) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 30; ++trial) {
    const int nx = 3, nu = 2, ny = 2, nd = 1, p = 7;
    const DiscreteModel model = RandomModel(rng, nx, nu, ny, nd);
    MpcConfig cfg;
    cfg.prediction_horizon = p;
    std::vector<int> move_step;
    if (trial % 2 == 0) {
      cfg.control_horizon = 3;
      move_step = {0, 1, 2};
    } else {
      cfg.blocking = {2, 3, 1};
      move_step = {0, 2, 5};
    }
    cfg.output_weights = V({1.0 + u(rng), 2.0});
    cfg.input_rate_weights = V({0.3, 0.1 + 0.05 * (u(rng) + 1)});
    cfg.input_weights = trial % 3 == 0 ? V({0.0, 0.0}) : V({0.2, 0.05});
    cfg.disturbance_model = DisturbanceModel::kNone;
    cfg.u_initial = V({u(rng), u(rng)});
    LinearMpc mpc(model, cfg);
    const Eigen::VectorXd x0 = Eigen::VectorXd::NullaryExpr(nx, [&] { return u(rng); });
    const Eigen::MatrixXd ref = Eigen::MatrixXd::NullaryExpr(ny, p, [&] { return u(rng); });
    const Eigen::MatrixXd md = Eigen::MatrixXd::NullaryExpr(nd, p, [&] { return u(rng); });
    const MpcResult& res = mpc.Step(x0, model.c * x0, ref, md);
    ASSERT_EQ(res.status, QpStatus::kOptimal);

    // Independent batch least squares.
    const int nm = static_cast<int>(move_step.size());
    const std::vector<Eigen::VectorXd> zero_moves(nm, Eigen::VectorXd::Zero(nu));
    const Eigen::VectorXd y0 = Simulate(model, x0, InputSequence(cfg.u_initial, zero_moves, move_step, p), md);
    Eigen::MatrixXd gy(p * ny, nm * nu), gu(p * nu, nm * nu);
    for (int k = 0; k < nm * nu; ++k) {
      std::vector<Eigen::VectorXd> moves = zero_moves;
      moves[k / nu](k % nu) = 1.0;
      const auto useq = InputSequence(cfg.u_initial, moves, move_step, p);
      gy.col(k) = Simulate(model, x0, useq, md) - y0;
      for (int l = 0; l < p; ++l) gu.col(k).segment(l * nu, nu) = useq[l] - cfg.u_initial;
    }
    Eigen::VectorXd rstack(p * ny), sq(p * ny), su(p * nu), u0(p * nu);
    for (int i = 0; i < p; ++i) {
      rstack.segment(i * ny, ny) = ref.col(i);
      sq.segment(i * ny, ny) = cfg.output_weights.cwiseSqrt();
      su.segment(i * nu, nu) = cfg.input_weights.cwiseSqrt();
      u0.segment(i * nu, nu) = cfg.u_initial;
    }
    const int rows = p * ny + nm * nu + p * nu;
    Eigen::MatrixXd lhs = Eigen::MatrixXd::Zero(rows, nm * nu);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(rows);
    lhs.topRows(p * ny) = sq.asDiagonal() * gy;
    rhs.head(p * ny) = sq.asDiagonal() * (rstack - y0);
    lhs.middleRows(p * ny, nm * nu) =
        cfg.input_rate_weights.replicate(nm, 1).cwiseSqrt().asDiagonal();
    lhs.bottomRows(p * nu) = su.asDiagonal() * gu;
    rhs.tail(p * nu) = -(su.asDiagonal() * u0);
    const Eigen::VectorXd du = lhs.householderQr().solve(rhs);
    EXPECT_LT((res.u - (cfg.u_initial + du.head(nu))).cwiseAbs().maxCoeff(), 1e-9) << trial;
    const Eigen::VectorXd ypred = y0 + gy * du;
    EXPECT_LT((Eigen::Map<const Eigen::VectorXd>(res.y_predicted.data(), p * ny) - ypred)
                  .cwiseAbs()
                  .maxCoeff(),
              1e-9);
    EXPECT_NEAR(res.cost, (lhs * du - rhs).squaredNorm(), 1e-9 * (1 + res.cost));
  }
}

// Independent discrete LQR gain by iterating the Riccati difference equation to convergence.
Eigen::MatrixXd LqrGain(const DiscreteModel& m, const Eigen::MatrixXd& q, const Eigen::MatrixXd& r) {
  Eigen::MatrixXd p = q;
  for (int it = 0; it < 10000; ++it) {
    const Eigen::MatrixXd k = (r + m.b.transpose() * p * m.b).ldlt().solve(m.b.transpose() * p * m.a);
    const Eigen::MatrixXd next = q + m.a.transpose() * p * (m.a - m.b * k);
    if ((next - p).norm() < 1e-13 * p.norm()) break;
    p = next;
  }
  return (r + m.b.transpose() * p * m.b).ldlt().solve(m.b.transpose() * p * m.a);
}

TEST(LinearMpcTest, LongHorizonGainApproachesDiscreteLqr) {
  // The thesis' x-axis closed loop X/Xd = 1.7455/(s^2 + 2.616 s + 1.7116) (eq. 3.13) in
  // controllable form with full state output, and the FL double integrator (two axes).
  ContinuousModel thesis_x;
  thesis_x.a = (Eigen::Matrix2d() << 0, 1, -1.7116, -2.616).finished();
  thesis_x.b = Eigen::Vector2d(0, 1.7455);
  thesis_x.c = Eigen::Matrix2d::Identity();
  const ContinuousModel fl = DoubleIntegrators(2);
  for (const ContinuousModel& c : {thesis_x, fl}) {
    const DiscreteModel d = DiscretizeZoh(c, 0.5);
    const int nx = d.nx(), nu = d.nu();
    MpcConfig cfg;
    cfg.prediction_horizon = 60;
    cfg.control_horizon = 60;
    cfg.output_weights = Eigen::VectorXd::LinSpaced(nx, 1.0, 2.0);
    cfg.input_rate_weights = Eigen::VectorXd::Zero(nu);
    cfg.input_weights = Eigen::VectorXd::Constant(nu, 0.5);
    cfg.disturbance_model = DisturbanceModel::kNone;
    LinearMpc mpc(d, cfg);
    const Eigen::MatrixXd k = LqrGain(d, cfg.output_weights.asDiagonal().toDenseMatrix(),
                                      cfg.input_weights.asDiagonal().toDenseMatrix());
    Eigen::MatrixXd k_mpc(nu, nx);
    for (int i = 0; i < nx; ++i) {
      mpc.Reset();
      const Eigen::VectorXd x = Eigen::VectorXd::Unit(nx, i);
      const MpcResult& res = mpc.Step(x, d.c * x, Eigen::VectorXd::Zero(nx));
      ASSERT_EQ(res.status, QpStatus::kOptimal);
      k_mpc.col(i) = -res.u;
    }
    EXPECT_LT((k_mpc - k).cwiseAbs().maxCoeff(), 1e-6 * (1 + k.cwiseAbs().maxCoeff()))
        << "MPC gain\n" << k_mpc << "\nLQR gain\n" << k;
  }
}

// Closed loop on the double integrator with a large step: inputs and rates stay within bounds,
// and both bounds are reached (they bite).
TEST(LinearMpcTest, InputAndRateBoundsAreRespected) {
  const DiscreteModel d = DiscretizeZoh(DoubleIntegrator(), 0.5);
  MpcConfig cfg;
  cfg.output_weights = V({10.0});
  cfg.input_rate_weights = V({0.01});
  cfg.u_min = V({-0.8});
  cfg.u_max = V({0.5});
  cfg.du_min = V({-0.3});
  cfg.du_max = V({0.2});
  cfg.disturbance_model = DisturbanceModel::kNone;
  LinearMpc mpc(d, cfg);
  Eigen::VectorXd x = Eigen::Vector2d(0, 0);
  double u_prev = 0.0;
  bool hit_u = false, hit_du = false;
  for (int k = 0; k < 80; ++k) {
    const MpcResult& res = mpc.Step(x, d.c * x, Eigen::VectorXd::Constant(1, 5.0));
    ASSERT_EQ(res.status, QpStatus::kOptimal) << k;
    const double u = res.u(0);
    EXPECT_LE(u, 0.5 + 1e-9);
    EXPECT_GE(u, -0.8 - 1e-9);
    EXPECT_LE(u - u_prev, 0.2 + 1e-9);
    EXPECT_GE(u - u_prev, -0.3 - 1e-9);
    hit_u |= std::fabs(u - 0.5) < 1e-9 || std::fabs(u + 0.8) < 1e-9;
    hit_du |= std::fabs(u - u_prev - 0.2) < 1e-9 || std::fabs(u - u_prev + 0.3) < 1e-9;
    x = d.a * x + d.b * res.u;
    u_prev = u;
  }
  EXPECT_TRUE(hit_u);
  EXPECT_TRUE(hit_du);
  EXPECT_NEAR(x(0), 5.0, 1e-3);
  EXPECT_EQ(mpc.counters().failures, 0);
  EXPECT_EQ(mpc.counters().solves, 80);
}

// y_measured = x + 0.5 (a constant output offset). With the output-disturbance estimator the
// measured output converges to the reference; without it the offset stays.
TEST(LinearMpcTest, OutputDisturbanceEstimatorRemovesConstantOffset) {
  ContinuousModel lag;
  lag.a = Eigen::MatrixXd::Constant(1, 1, -1.0);
  lag.b = Eigen::MatrixXd::Constant(1, 1, 1.0);
  lag.c = Eigen::MatrixXd::Identity(1, 1);
  const DiscreteModel d = DiscretizeZoh(lag, 0.5);
  for (DisturbanceModel dm : {DisturbanceModel::kOutput, DisturbanceModel::kNone}) {
    MpcConfig cfg;
    cfg.disturbance_model = dm;
    LinearMpc mpc(d, cfg);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(1);
    double y = 0.0;
    for (int k = 0; k < 200; ++k) {
      y = x(0) + 0.5;
      const MpcResult& res = mpc.Step(x, Eigen::VectorXd::Constant(1, y), Eigen::VectorXd::Constant(1, 1.0));
      x = d.a * x + d.b * res.u;
    }
    if (dm == DisturbanceModel::kOutput) {
      EXPECT_NEAR(y, 1.0, 1e-6);
      EXPECT_NEAR(mpc.disturbance_estimate()(0), 0.5, 1e-6);
    } else {
      EXPECT_GT(std::fabs(y - 1.0), 0.4);
    }
  }
}

// An affine model (as a Taylor linearization gives): x' = -x + u + 2. The constant enters as a
// measured disturbance held at 1 (bd = 2); the closed loop settles at y = r with u = r - 2.
TEST(LinearMpcTest, AffineTermAsUnitMeasuredDisturbance) {
  ContinuousModel lag;
  lag.a = Eigen::MatrixXd::Constant(1, 1, -1.0);
  lag.b = Eigen::MatrixXd::Constant(1, 1, 1.0);
  lag.c = Eigen::MatrixXd::Identity(1, 1);
  lag.bd = Eigen::MatrixXd::Constant(1, 1, 2.0);
  const DiscreteModel d = DiscretizeZoh(lag, 0.5);
  MpcConfig cfg;
  cfg.disturbance_model = DisturbanceModel::kNone;
  LinearMpc mpc(d, cfg);
  // Plant: exact solution of x' = -x + u + 2 over a sample with u held.
  const double e = std::exp(-0.5);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(1);
  Eigen::VectorXd u;
  for (int k = 0; k < 200; ++k) {
    u = mpc.Step(x, x, V({1.0}), Eigen::MatrixXd::Ones(1, 1)).u;
    x(0) = e * x(0) + (1 - e) * (u(0) + 2.0);
  }
  EXPECT_NEAR(x(0), 1.0, 1e-6);
  EXPECT_NEAR(u(0), -1.0, 1e-6);
  // Without the md preview the call is rejected (held), not silently wrong.
  EXPECT_TRUE(mpc.Step(x, x, V({1.0})).held);
}

// The plant is a double integrator whose input carries a constant offset (the FL loop's model
// mismatch): x+ = A x + B (u + 0.3). The input-disturbance estimator tracks without offset.
TEST(LinearMpcTest, InputDisturbanceEstimatorRemovesInputOffset) {
  const DiscreteModel d = DiscretizeZoh(DoubleIntegrator(), 0.5);
  for (DisturbanceModel dm : {DisturbanceModel::kInput, DisturbanceModel::kNone}) {
    MpcConfig cfg;
    cfg.disturbance_model = dm;
    cfg.u_min = V({-2.0});
    cfg.u_max = V({2.0});
    LinearMpc mpc(d, cfg);
    Eigen::VectorXd x = Eigen::Vector2d(0, 0);
    for (int k = 0; k < 300; ++k) {
      const MpcResult& res = mpc.Step(x, d.c * x, Eigen::VectorXd::Constant(1, 1.0));
      x = d.a * x + d.b * (res.u + Eigen::VectorXd::Constant(1, 0.3));
    }
    if (dm == DisturbanceModel::kInput) {
      EXPECT_NEAR(x(0), 1.0, 1e-6);
      EXPECT_NEAR(mpc.disturbance_estimate()(0), 0.3, 1e-6);
    } else {
      EXPECT_GT(std::fabs(x(0) - 1.0), 0.1);
    }
  }
}

// From r = 2 with r_dot = +1 and |u| <= 0.2, y <= 1 cannot be met anywhere on the horizon with
// hard bounds (the best the inputs can do is computed by simulation below); the soft bound
// still solves, with a slack at least the unavoidable violation.
TEST(LinearMpcTest, OutputBoundsAreSoftened) {
  const DiscreteModel d = DiscretizeZoh(DoubleIntegrator(), 0.5);
  MpcConfig cfg;
  cfg.u_min = V({-0.2});
  cfg.u_max = V({0.2});
  cfg.y_max = V({1.0});
  cfg.disturbance_model = DisturbanceModel::kNone;
  LinearMpc mpc(d, cfg);
  const Eigen::Vector2d x0(2.0, 1.0);
  // Full braking from the first sample gives the smallest outputs reachable over the horizon;
  // the first predicted output is reached whatever the input, so even it violates y_max.
  Eigen::Vector2d x = x0;
  x = d.a * x + d.b * Eigen::VectorXd::Constant(1, -0.2);
  const double unavoidable = x(0) - 1.0;
  ASSERT_GT(unavoidable, 0.5);
  const MpcResult& res = mpc.Step(x0, d.c * x0, Eigen::VectorXd::Constant(1, 0.0));
  EXPECT_EQ(res.status, QpStatus::kOptimal);
  EXPECT_FALSE(res.held);
  EXPECT_GE(res.slack, unavoidable - 1e-9);
  EXPECT_NEAR(res.u(0), -0.2, 1e-9);
  // Every predicted output is within y_max + slack.
  EXPECT_LE(res.y_predicted.maxCoeff(), 1.0 + res.slack + 1e-9);
  // When the bound can be met, it is (slack ~ 0) even against the reference's pull.
  LinearMpc mpc2(d, cfg);
  const Eigen::Vector2d x1(0.0, 0.0);
  Eigen::VectorXd xs = x1;
  for (int k = 0; k < 60; ++k) {
    const MpcResult& r2 = mpc2.Step(xs, d.c * xs, Eigen::VectorXd::Constant(1, 3.0));
    ASSERT_EQ(r2.status, QpStatus::kOptimal);
    xs = d.a * xs + d.b * r2.u;
    EXPECT_LE(xs(0), 1.0 + 1e-3) << k;
  }
  EXPECT_NEAR(xs(0), 1.0, 1e-3);
}

// Receding horizon with active bounds: starting each QP from the previous active set needs fewer
// working-set changes in total than cold starts, and gives the same inputs.
TEST(LinearMpcTest, WarmStartReducesIterations) {
  // Encirclement-sized: two double integrators (r, theta), outputs r, theta_dot.
  ContinuousModel fl = DoubleIntegrators(2);
  fl.c = Eigen::MatrixXd::Zero(2, 4);
  fl.c(0, 0) = fl.c(1, 3) = 1.0;
  const DiscreteModel d = DiscretizeZoh(fl, 0.5);
  MpcConfig cfg;
  cfg.output_weights = V({1.0, 5.0});
  cfg.u_min = V({-0.3, -0.2});
  cfg.u_max = V({0.3, 0.2});
  cfg.du_min = V({-0.1, -0.1});
  cfg.du_max = V({0.1, 0.1});
  cfg.y_min = V({0.5, -0.5});
  cfg.y_max = V({4.0, 0.5});
  cfg.disturbance_model = DisturbanceModel::kNone;
  MpcConfig cold_cfg = cfg;
  cold_cfg.warm_start = false;
  LinearMpc warm(d, cfg), cold(d, cold_cfg);
  Eigen::VectorXd xw = Eigen::Vector4d(3.0, 0.0, 0.0, 0.0), xc = xw;
  long warm_iters = 0, cold_iters = 0;
  for (int k = 0; k < 60; ++k) {
    // A square wave on both references keeps the bounds switching on and off.
    const Eigen::Vector2d ref = (k / 15) % 2 ? Eigen::Vector2d(1.0, 0.4) : Eigen::Vector2d(3.5, -0.4);
    const MpcResult rw = warm.Step(xw, d.c * xw, ref);
    const MpcResult rc = cold.Step(xc, d.c * xc, ref);
    ASSERT_EQ(rw.status, QpStatus::kOptimal);
    ASSERT_EQ(rc.status, QpStatus::kOptimal);
    EXPECT_LT((rw.u - rc.u).cwiseAbs().maxCoeff(), 1e-9);
    warm_iters += rw.iterations;
    cold_iters += rc.iterations;
    xw = d.a * xw + d.b * rw.u;
    xc = d.a * xc + d.b * rc.u;
  }
  std::printf("QP working-set changes over 60 steps: warm %ld, cold %ld\n", warm_iters, cold_iters);
  EXPECT_GT(cold_iters, 60);  // constraints are active for much of the run
  EXPECT_LT(4 * warm_iters, 3 * cold_iters) << "warm " << warm_iters << " cold " << cold_iters;
}

TEST(LinearMpcTest, FailuresHoldThePreviousInputAndAreCounted) {
  const DiscreteModel d = DiscretizeZoh(DoubleIntegrator(), 0.5);
  MpcConfig cfg;
  cfg.u_min = V({-0.1});
  cfg.u_max = V({0.1});
  cfg.max_qp_iterations = 1;
  cfg.disturbance_model = DisturbanceModel::kNone;
  LinearMpc mpc(d, cfg);
  mpc.SetPreviousInput(V({0.05}));
  // Far from the reference: more than one working-set change is needed -> max iterations.
  const MpcResult& r = mpc.Step(Eigen::Vector2d(0, 0), V({0.0}), V({100.0}));
  EXPECT_EQ(r.status, QpStatus::kMaxIterations);
  EXPECT_TRUE(r.held);
  EXPECT_DOUBLE_EQ(r.u(0), 0.05);
  EXPECT_EQ(mpc.counters().failures, 1);
  // Non-finite or mis-sized measurements: held, counted, no throw, no NaN.
  Eigen::Vector2d bad(std::nan(""), 0.0);
  const MpcResult& r2 = mpc.Step(bad, V({0.0}), V({1.0}));
  EXPECT_TRUE(r2.held);
  EXPECT_TRUE(r2.u.allFinite());
  mpc.Step(Eigen::Vector3d(0, 0, 0), V({0.0}), V({1.0}));
  mpc.Step(Eigen::Vector2d(0, 0), V({0.0}), Eigen::Vector2d(1.0, 2.0));
  EXPECT_EQ(mpc.counters().failures, 4);
  EXPECT_EQ(mpc.counters().solves, 4);
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MpcConfigTest, BadValuesThrowNamingTheValue) {
  const DiscreteModel d = DiscretizeZoh(DoubleIntegrator(), 0.5);
  auto make = [&](auto edit) {
    MpcConfig c;
    edit(c);
    return ErrorOf([&] { LinearMpc mpc(d, c); });
  };
  EXPECT_NE(make([](MpcConfig& c) { c.prediction_horizon = 0; }).find("prediction_horizon"),
            std::string::npos);
  EXPECT_NE(make([](MpcConfig& c) { c.control_horizon = 9; }).find("control_horizon"),
            std::string::npos);
  EXPECT_NE(make([](MpcConfig& c) { c.output_weights = V({1, 2}); }).find("output_weights"),
            std::string::npos);
  EXPECT_NE(make([](MpcConfig& c) { c.input_rate_weights = V({-1}); }).find("input_rate_weights[0] = -1"),
            std::string::npos);
  EXPECT_NE(make([](MpcConfig& c) { c.u_min = V({1}); c.u_max = V({0}); }).find("u_min[0] = 1"),
            std::string::npos);
  EXPECT_NE(make([](MpcConfig& c) { c.du_min = V({0.1}); }).find("du_min[0] = 0.1"),
            std::string::npos);
  EXPECT_NE(make([](MpcConfig& c) { c.blocking = {4, 5}; }).find("blocking"), std::string::npos);
  EXPECT_NE(make([](MpcConfig& c) { c.ecr_weight = 0; }).find("ecr_weight"), std::string::npos);
  EXPECT_NE(make([](MpcConfig& c) { c.u_initial = V({3}); c.u_max = V({1}); }).find("u_initial"),
            std::string::npos);
  // Zero rate and input weights with an output the input cannot reach: not strictly convex.
  EXPECT_NE(make([](MpcConfig& c) {
              c.input_rate_weights = V({0});
              c.output_weights = V({0});
            }).find("not strictly convex"),
            std::string::npos);
  EXPECT_EQ(make([](MpcConfig&) {}), "");
}

TEST(MpcConfigTest, ReadsYamlWithBroadcastInfinityAndErrors) {
  const YAML::Node node = YAML::Load(
      "prediction_horizon: 10\ncontrol_horizon: 3\noutput_weights: [1, 2]\n"
      "input_rate_weights: 0.5\nu_min: [-1, .nan]\nu_max: [1, .inf]\n"
      "y_min: [null, -2]\ndisturbance_estimator: false\nother: 1\n");
  {
    YamlMap bad(node, "t.yaml", "tactic.mpc");
    const std::string err = ErrorOf([&] { ReadMpcConfig(bad, 2, 2); });
    EXPECT_NE(err.find("u_min"), std::string::npos) << err;
    EXPECT_NE(err.find("t.yaml:5"), std::string::npos) << err;
  }
  YAML::Node ok = YAML::Clone(node);
  ok["u_min"] = YAML::Load("[-1, -.inf]");
  YamlMap map(ok, "t.yaml", "tactic.mpc");
  const MpcConfig c = ReadMpcConfig(map, 2, 2);
  EXPECT_EQ(c.prediction_horizon, 10);
  EXPECT_EQ(c.control_horizon, 3);
  EXPECT_EQ(c.output_weights, V({1, 2}));
  EXPECT_EQ(c.input_rate_weights, V({0.5, 0.5}));
  EXPECT_EQ(c.u_min(0), -1.0);
  EXPECT_TRUE(std::isinf(c.u_min(1)) && c.u_min(1) < 0);
  EXPECT_TRUE(std::isinf(c.u_max(1)) && c.u_max(1) > 0);
  EXPECT_TRUE(std::isinf(c.y_min(0)) && c.y_min(0) < 0);
  EXPECT_EQ(c.y_min(1), -2.0);
  EXPECT_EQ(c.disturbance_model, DisturbanceModel::kNone);
  EXPECT_EQ(c.ecr_weight, 1e5);
  // Unknown keys are left to the caller's Finish().
  EXPECT_THROW(map.Finish(), InputError);
  // Wrong list length names the key.
  YamlMap short_map(YAML::Load("output_weights: [1, 2, 3]\n"), "t.yaml", "");
  EXPECT_NE(ErrorOf([&] { ReadMpcConfig(short_map, 2, 2); }).find("output_weights"),
            std::string::npos);
  // Invalid combination caught by the shared validation.
  YamlMap inv(YAML::Load("u_min: 2\nu_max: 1\n"), "t.yaml", "");
  EXPECT_NE(ErrorOf([&] { ReadMpcConfig(inv, 1, 1); }).find("u_min[0] = 2"), std::string::npos);
}

}  // namespace
}  // namespace tacsim::mpc
