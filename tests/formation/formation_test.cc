// Tests of the leader-follower error dynamics, routes and the formation tactic.
#include <gtest/gtest.h>

#include <cmath>

#include "controllers/formation/error_dynamics.h"
#include "controllers/formation/formation.h"
#include "controllers/formation/leader_tracker.h"
#include "controllers/formation/route.h"
#include "controllers/team_keys.h"
#include "src/vehicle/plant_model.h"

namespace tacsim::formation {
namespace {

// Simulates p_ddot = -a1 p_dot - a0 p + b u for one axis by RK4 with u held [independent of the
// model code under test].
void PlantStep(const AxisModel& m, double u, double dt, double* p, double* v) {
  auto f = [&](double pp, double vv, double* dp, double* dv) {
    *dp = vv;
    *dv = -m.a1 * vv - m.a0 * pp + m.b * u;
  };
  double k1p, k1v, k2p, k2v, k3p, k3v, k4p, k4v;
  f(*p, *v, &k1p, &k1v);
  f(*p + 0.5 * dt * k1p, *v + 0.5 * dt * k1v, &k2p, &k2v);
  f(*p + 0.5 * dt * k2p, *v + 0.5 * dt * k2v, &k3p, &k3v);
  f(*p + dt * k3p, *v + dt * k3v, &k4p, &k4v);
  *p += dt / 6 * (k1p + 2 * k2p + 2 * k3p + k4p);
  *v += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
}

TEST(ErrorDynamics, MatchesDifferenceOfTwoPlantsFromTransferFunctions) {
  const PlantModel plant;  // eq. 3.13 / 3.14
  const auto model = ErrorDynamicsModel(plant);
  const auto d = mpc::DiscretizeZoh(model, 0.5);
  // Leader and follower simulated separately, each from its transfer function.
  double pl[2] = {1.0, -2.0}, vl[2] = {0.1, 0.0}, pf[2] = {0.0, 0.5}, vf[2] = {0.0, 0.2};
  Eigen::Vector4d x(pl[0] - pf[0], vl[0] - vf[0], pl[1] - pf[1], vl[1] - vf[1]);
  const AxisModel* ax[2] = {&plant.x, &plant.y};
  for (int k = 0; k < 20; ++k) {
    const Eigen::Vector2d ul(0.3 * k, -0.1 * k), uf(std::sin(0.3 * k), 0.2 * k);
    for (int i = 0; i < 500; ++i) {
      for (int a = 0; a < 2; ++a) {
        PlantStep(*ax[a], ul(a), 0.001, &pl[a], &vl[a]);
        PlantStep(*ax[a], uf(a), 0.001, &pf[a], &vf[a]);
      }
    }
    x = d.a * x + d.b * uf + d.bd * ul;
    EXPECT_NEAR(x(0), pl[0] - pf[0], 1e-6);
    EXPECT_NEAR(x(1), vl[0] - vf[0], 1e-6);
    EXPECT_NEAR(x(2), pl[1] - pf[1], 1e-6);
    EXPECT_NEAR(x(3), vl[1] - vf[1], 1e-6);
  }
}

TEST(ErrorDynamics, SteadySetpointHoldsOffsetAndInverseTracksRamp) {
  const PlantModel plant;
  // Follower setpoint for a steady offset: the DC gain b/a0 of each axis applied to the
  // setpoint difference gives back the offset.
  const Eigen::Vector2d e = SteadyFollowerSetpoint(plant, {2.0, 3.0}, {1.0, -1.0});
  EXPECT_NEAR(plant.x.b / plant.x.a0 * (2.0 - e.x()), 1.0, 1e-12);
  EXPECT_NEAR(plant.y.b / plant.y.a0 * (3.0 - e.y()), -1.0, 1e-12);
  // Model inversion: the plant driven by Pd(t) for p(t) = v t, started on the ramp, stays on it.
  double p = 0.0, v = 0.2;
  for (int i = 0; i < 20000; ++i) {
    const double t = i * 0.001;
    const double u = InverseModelSetpoint(plant, {0.2 * t, 0}, {0.2, 0}, {0, 0}).x();
    PlantStep(plant.x, u, 0.001, &p, &v);
  }
  EXPECT_NEAR(p, 0.2 * 20.0, 1e-3);
  EXPECT_NEAR(v, 0.2, 1e-4);
  // The path velocity recovered from the setpoint rate: at constant velocity the setpoints one
  // second and (1, 1) m apart on the path differ by a0 / b (1, 1), a rate that encodes a path
  // velocity of (1, 1) m/s whatever the velocity (0.2, -0.1) the setpoints carry.
  const Eigen::Vector2d r = PathVelocityFromSetpointRate(
      plant, InverseModelSetpoint(plant, {1, 1}, {0.2, -0.1}, {0, 0}) -
                 InverseModelSetpoint(plant, {0, 0}, {0.2, -0.1}, {0, 0}));
  EXPECT_NEAR(r.x(), 1.0, 1e-12);
  EXPECT_NEAR(r.y(), 1.0, 1e-12);
  // Hand value per axis: a setpoint rate of a0 / b * 0.2 is a path speed of 0.2 m/s.
  EXPECT_NEAR(PathVelocityFromSetpointRate(plant, {plant.x.a0 / plant.x.b * 0.2, 0}).x(), 0.2,
              1e-12);
  EXPECT_NEAR(PathVelocityFromSetpointRate(plant, {0, plant.y.a0 / plant.y.b * -0.3}).y(), -0.3,
              1e-12);
}

TEST(NamedSlots, ThesisFigure34Geometry) {
  // Triangle: 3 m "in x and y" behind the leader (sec. 4.3.1.1); cross: fourth UAV 6 m behind.
  EXPECT_EQ(NamedSlot("triangle", 1), Eigen::Vector2d(-1, 1));
  EXPECT_EQ(NamedSlot("cross", 3), Eigen::Vector2d(-2, 0));
  EXPECT_EQ(NamedSlot("line_abreast", 2), Eigen::Vector2d(0, -1));
  EXPECT_THROW(NamedSlot("triangel", 1), InputError);
  EXPECT_THROW(NamedSlot("triangle", 3), InputError);
  const Eigen::Vector2d w = BodyToWorld({0, 1}, -M_PI / 2);  // heading -y: left is +x
  EXPECT_NEAR(w.x(), 1.0, 1e-12);
  EXPECT_NEAR(w.y(), 0.0, 1e-12);
}

TEST(Route, TrapezoidLegsAndLoop) {
  const Route r = Route::Polyline({0, 0}, {{1, 0}, {1, 1}}, 0.1, 0.05, true);
  // Leg of 1 m at 0.1 m/s, 0.05 m/s^2: 2 s up, 8 s cruise, 2 s down = 12 s.
  EXPECT_NEAR(r.Sample(1.0).position_m.x(), 0.5 * 0.05 * 1.0, 1e-12);
  EXPECT_NEAR(r.Sample(6.0).speed_mps, 0.1, 1e-12);
  EXPECT_NEAR(r.Sample(12.0).position_m.x(), 1.0, 1e-9);
  EXPECT_NEAR(r.Sample(24.0).position_m.y(), 1.0, 1e-9);
  // Loop back to the first waypoint (1, 0), then repeat (1,0)->(1,1).
  EXPECT_NEAR(r.Sample(36.0).position_m.y(), 0.0, 1e-9);
  EXPECT_NEAR(r.Sample(42.0).position_m.y(), 0.5, 1e-9);
  // Velocity is the derivative of position (central difference).
  for (double t : {0.7, 5.0, 11.3, 30.0}) {
    const Eigen::Vector2d fd = (r.Sample(t + 1e-5).position_m - r.Sample(t - 1e-5).position_m) / 2e-5;
    EXPECT_NEAR((fd - r.Sample(t).velocity_mps).norm(), 0.0, 1e-6);
  }
}

// A closed-loop test on the identified linear plants: leader flies +x at 0.2 m/s, follower
// must hold (-3, 3) and match the speed; one packet in three is lost.
// A leader packet with the route feed-forward (team_keys.h): the prediction over the packet's
// age is the constant-acceleration motion, and the predicted setpoint is the model inversion
// (InverseModelSetpoint) of the predicted motion, computed here independently.
TEST(LeaderTracker, RouteFeedForwardExtrapolatesAtConstantAcceleration) {
  PlantModel plant;
  plant.y = {0.5225, 1.8250, 0.5215};  // models/plant_lab_aero.yaml, y
  const Eigen::Vector2d p0(0.2, 2.0), v0(0.0, -0.06), a0(0.0, -0.05);
  Message m;
  m.sender = 1;
  m.sent_time_s = 10.0;
  m.mode = "formation";
  m.position_m << p0, 0.6;
  m.velocity_mps << v0, 0;
  m.setpoint_m << InverseModelSetpoint(plant, p0, v0, a0), 0.6;
  m.payload[team::kRouteVx] = v0.x();
  m.payload[team::kRouteVy] = v0.y();
  m.payload[team::kRouteAx] = a0.x();
  m.payload[team::kRouteAy] = a0.y();
  LeaderTracker tracker(1, plant, 0.0);
  tracker.Update({m});
  const double tau = 0.5;
  const LeaderPrediction lp = tracker.Predict(10.0 + tau);
  const Eigen::Vector2d p = p0 + v0 * tau + 0.5 * a0 * tau * tau, v = v0 + a0 * tau;
  EXPECT_LT((lp.position_m - p).norm(), 1e-12);
  EXPECT_LT((lp.velocity_mps - v).norm(), 1e-12);
  EXPECT_LT((lp.setpoint_m - InverseModelSetpoint(plant, p, v, a0)).norm(), 1e-12);
  // The setpoint rate: finite difference of the inversion along the same motion.
  const double h = 1e-5;
  const Eigen::Vector2d sp_h = InverseModelSetpoint(plant, p + v * h + 0.5 * a0 * h * h, v + a0 * h, a0);
  EXPECT_LT((lp.setpoint_rate_mps - (sp_h - InverseModelSetpoint(plant, p, v, a0)) / h).norm(), 1e-5);
  // Without the payload the old path-velocity estimate (b / a0 of the setpoint rate) is used:
  // from a single packet the rate is unknown (zero), so the leader is held where it was.
  m.payload.erase(team::kRouteVx);
  LeaderTracker plain(1, plant, 0.0);
  plain.Update({m});
  EXPECT_LT((plain.Predict(10.0 + tau).position_m - p0).norm(), 1e-12);
}

TEST(FormationTactic, FollowerHoldsSlotOnLinearPlantsWithLoss) {
  TacticContext ctx;
  ctx.team_size = 2;
  ctx.period_s = 0.5;
  FormationConfig lc;
  lc.leader = true;
  lc.route = Route::Heading({0, 0}, 0.0, 0.2, 0.05);
  ctx.self_index = 0;
  FormationTactic leader(ctx, lc);
  FormationConfig fc;
  fc.leader_index = 0;
  fc.offset_m = {-3, 3};
  fc.mpc = DefaultFollowerMpcConfig();
  ctx.self_index = 1;
  ctx.initial_position_m = {0, 4, 0};
  FormationTactic follower(ctx, fc);
  const PlantModel plant;
  double p[2][2] = {{0, 0}, {0, 4}}, v[2][2] = {{0, 0}, {0, 0}};
  std::vector<Message> inbox;
  double err = 0, speed = 0;
  int n = 0;
  for (int k = 0; k < 300; ++k) {
    Observation o[2];
    for (int i = 0; i < 2; ++i) {
      o[i].time_s = 0.5 * k;
      o[i].self_index = i;
      o[i].estimate.position_m = {p[i][0], p[i][1], 0.6};
      o[i].estimate.velocity_mps = {v[i][0], v[i][1], 0};
    }
    o[1].inbox = inbox;
    const Command cl = leader.Step(o[0]);
    const Command cf = follower.Step(o[1]);
    ASSERT_TRUE(cf.setpoint.position_m.allFinite());
    inbox.clear();
    if (k % 3 != 2) inbox = cl.outgoing;  // loss
    if (k >= 200 && std::isfinite(cf.diagnostics[1])) {  // speed is NaN after a lost packet
      err += cf.diagnostics[0];
      speed += cf.diagnostics[1];
      ++n;
    }
    for (int s = 0; s < 500; ++s) {
      PlantStep(plant.x, cl.setpoint.position_m.x(), 0.001, &p[0][0], &v[0][0]);
      PlantStep(plant.y, cl.setpoint.position_m.y(), 0.001, &p[0][1], &v[0][1]);
      PlantStep(plant.x, cf.setpoint.position_m.x(), 0.001, &p[1][0], &v[1][0]);
      PlantStep(plant.y, cf.setpoint.position_m.y(), 0.001, &p[1][1], &v[1][1]);
    }
  }
  ASSERT_GT(n, 40);
  EXPECT_LT(err / n, 0.01);                       // [m]
  EXPECT_NEAR(speed / n, 0.2, 0.2 * 0.01);        // within 1 %
  EXPECT_NEAR(p[1][0] - p[0][0], -3.0, 0.02);
  EXPECT_NEAR(p[1][1] - p[0][1], 3.0, 0.02);
}

}  // namespace
}  // namespace tacsim::formation
