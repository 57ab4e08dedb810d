// The contact gate against MuJoCo's own collision detection: whenever the gate says a step cannot
// have a contact, mj_collision (contacts on) finds none, over random poses around the floor.
#include "src/sim/contact_gate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>
#include <string>

namespace tacsim {
namespace {

struct World {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  int body = -1, qpos = -1, qvel = -1;
  explicit World(const std::string& xml_path) {
    char error[512] = "";
    m = mj_loadXML(xml_path.c_str(), nullptr, error, sizeof(error));
    EXPECT_NE(m, nullptr) << error;
    d = mj_makeData(m);
    body = mj_name2id(m, mjOBJ_BODY, "qball");
    const int j = m->body_jntadr[body];
    qpos = m->jnt_qposadr[j];
    qvel = m->jnt_dofadr[j];
    mj_forward(m, d);
  }
  ~World() {
    mj_deleteData(d);
    mj_deleteModel(m);
  }
  void Place(double z, double roll, double pitch, double vz) {
    mj_resetData(m, d);
    d->qpos[qpos + 2] = z;
    const mjtNum quat[4] = {std::cos(0.5 * roll) * std::cos(0.5 * pitch), std::sin(0.5 * roll) * std::cos(0.5 * pitch),
                            std::cos(0.5 * roll) * std::sin(0.5 * pitch), -std::sin(0.5 * roll) * std::sin(0.5 * pitch)};
    mju_copy4(d->qpos + qpos + 3, quat);
    d->qvel[qvel + 2] = vz;
  }
};

const std::string kQball = std::string(TACSIM_SOURCE_DIR) + "/models/qball_x4.xml";

TEST(ContactGate, NeverClaimsNoContactWhereMujocoFindsOne) {
  World w(kQball);
  const ContactGate gate(w.m, w.d, w.body, w.qpos, w.qvel);
  ASSERT_TRUE(gate.active());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> z(-0.1, 0.5), angle(-3.2, 3.2);
  int impossible = 0, touching = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    w.Place(z(rng), angle(rng), 0.5 * angle(rng), 0.0);
    const bool gated = gate.ContactsImpossible(w.m, w.d);
    mj_forward(w.m, w.d);  // contacts on: MuJoCo's own answer
    if (gated) {
      ++impossible;
      EXPECT_EQ(w.d->ncon, 0) << "trial " << trial << " z " << w.d->qpos[w.qpos + 2];
    }
    touching += w.d->ncon > 0;
  }
  // Both kinds of pose were drawn, and the gate does switch contacts off for many of them.
  EXPECT_GT(touching, 400);
  EXPECT_GT(impossible, 1000);
}

TEST(ContactGate, OffInFlightOnAtRestOnTheFloor) {
  World w(kQball);
  ContactGate gate(w.m, w.d, w.body, w.qpos, w.qvel);
  w.Place(0.6, 0.0, 0.0, 0.0);
  gate.Apply(w.m, w.d);
  EXPECT_TRUE(w.m->opt.disableflags & mjDSBL_CONTACT);
  w.Place(0.09, 0.0, 0.0, 0.0);  // the model's own resting pose on its feet
  gate.Apply(w.m, w.d);
  EXPECT_FALSE(w.m->opt.disableflags & mjDSBL_CONTACT);
  mj_forward(w.m, w.d);
  EXPECT_GT(w.d->ncon, 0);
}

TEST(ContactGate, CountsTheTravelOfTheStep) {
  World w(kQball);
  const ContactGate gate(w.m, w.d, w.body, w.qpos, w.qvel);
  w.Place(0.25, 0.0, 0.0, 0.0);
  EXPECT_TRUE(gate.ContactsImpossible(w.m, w.d));
  w.Place(0.25, 0.0, 0.0, -200.0);  // 0.2 m per 1 ms step: may reach the floor within the step
  EXPECT_FALSE(gate.ContactsImpossible(w.m, w.d));
  w.d->qvel[w.qvel + 2] = std::nan("");
  EXPECT_FALSE(gate.ContactsImpossible(w.m, w.d));
}

// RK4 collides at its stages too: a vehicle falling onto the floor, stepped with RK4 and contacts
// gated step by step, feels the floor at the same step, bit for bit, as with contacts always on.
TEST(ContactGate, Rk4StepsAreTheSameAsWithContactsAlwaysOn) {
  World gated(kQball), always(kQball);
  gated.m->opt.integrator = always.m->opt.integrator = mjINT_RK4;
  const ContactGate gate(gated.m, gated.d, gated.body, gated.qpos, gated.qvel);
  for (World* w : {&gated, &always}) w->Place(0.4, 0.3, -0.2, -1.5);
  int off = 0;
  for (int step = 0; step < 600; ++step) {
    gate.Apply(gated.m, gated.d);
    off += (gated.m->opt.disableflags & mjDSBL_CONTACT) != 0;
    mj_step(gated.m, gated.d);
    mj_step(always.m, always.d);
  }
  EXPECT_GT(off, 50);  // gated while it fell
  for (int k = 0; k < gated.m->nq; ++k) EXPECT_EQ(gated.d->qpos[k], always.d->qpos[k]) << k;
  EXPECT_LT(gated.d->qpos[gated.qpos + 2], 0.2);  // it did land
}

// The RK4 allowance, where it matters: poses with one foot pointing straight down (so the gate's
// bounding sphere about the root is tight: the foot is as low as the bound says), with vertical
// speeds and motor thrusts. RK4's later stages sit where the stage velocities (the start velocity
// plus what the step's acceleration adds) carry the vehicle: a few micrometres lower than |v| dt
// at 1 kHz under gravity. Half the poses lie in the band just above where a gate counting only
// |v| dt (the Euler rule: the same gate on the model set to Euler) would switch contacts off, the
// other half above the RK4 allowance. One step from each pose, gated and with contacts always on,
// must agree bit for bit; above the allowance the gate does switch contacts off.
TEST(ContactGate, Rk4AllowanceCoversTheStagesOverManyPosesNearTheFloor) {
  World gated(kQball), always(kQball), euler(kQball);
  gated.m->opt.integrator = always.m->opt.integrator = mjINT_RK4;
  euler.m->opt.integrator = mjINT_EULER;
  const ContactGate gate(gated.m, gated.d, gated.body, gated.qpos, gated.qvel);
  // foot0 sits at (0.15, 0, -0.078) in the body: pitching by atan2(0.15, 0.078) about y puts it
  // straight below the root.
  const double pitch_down = std::atan2(0.15, 0.078);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0), vz(-2.0, 0.5);
  int band = 0, above = 0, above_off = 0, band_off = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double v = vz(rng), pitch = pitch_down + 0.002 * (unit(rng) - 0.5);
    std::vector<double> ctrl(gated.m->nu);
    for (double& c : ctrl) c = unit(rng) * gated.m->actuator_ctrlrange[1];  // anywhere in the motors' range
    // The lowest root height the Euler rule allows for this pose and speed, by bisection.
    double lo = 0.0, hi = 1.0;
    for (int it = 0; it < 40; ++it) {  // 1 m / 2^40: 1e-12 m
      const double mid = 0.5 * (lo + hi);
      euler.Place(mid, 0.0, pitch, v);
      (gate.ContactsImpossible(euler.m, euler.d) ? hi : lo) = mid;
    }
    const bool in_band = trial % 2 == 0;
    // The band: the first 10 um above it, where the stages' extra travel lies. Above: beyond the
    // allowance (10 m/s x 1 ms = 1 cm).
    const double z = hi + (in_band ? 1e-5 * unit(rng) : 0.011 + 0.01 * unit(rng));
    for (World* w : {&gated, &always}) {
      w->Place(z, 0.0, pitch, v);
      // Thrust now: the motor filter's state (120 N per unit, up to 6 N a rotor), and its command.
      for (int a = 0; a < w->m->nu; ++a) w->d->ctrl[a] = w->d->act[a] = ctrl[a];
    }
    gate.Apply(gated.m, gated.d);
    const bool contacts_off = gated.m->opt.disableflags & mjDSBL_CONTACT;
    (in_band ? band : above) += 1;
    (in_band ? band_off : above_off) += contacts_off;
    mj_step(gated.m, gated.d);
    mj_step(always.m, always.d);
    bool same = true;
    for (int k = 0; k < gated.m->nq; ++k) same = same && gated.d->qpos[k] == always.d->qpos[k];
    for (int k = 0; k < gated.m->nv; ++k) same = same && gated.d->qvel[k] == always.d->qvel[k];
    EXPECT_TRUE(same) << "trial " << trial << ": z " << z << " vz " << v << (in_band ? " (band)" : " (above)")
                      << ", contacts " << (contacts_off ? "off" : "on");
  }
  std::printf("gated: %d of %d poses in the band, %d of %d above the allowance\n", band_off, band, above_off, above);
  EXPECT_EQ(band_off, 0);
  EXPECT_EQ(above_off, above);
}

TEST(ContactGate, KeepsContactsTheModelDisablesItself) {
  World w(kQball);
  w.m->opt.disableflags |= mjDSBL_CONTACT;
  const ContactGate gate(w.m, w.d, w.body, w.qpos, w.qvel);
  w.Place(0.09, 0.0, 0.0, 0.0);
  gate.Apply(w.m, w.d);
  EXPECT_TRUE(w.m->opt.disableflags & mjDSBL_CONTACT);
}

TEST(ContactGate, GeomsThatCannotPairDoNotHoldContactsOn) {
  World w(kQball);
  // The cage (contype 2) never pairs with the floor (contype 1): only the feet count. Just above
  // the feet's reach, but with the cage sphere (0.35 m) reaching the floor, contacts are off.
  const ContactGate gate(w.m, w.d, w.body, w.qpos, w.qvel);
  w.Place(0.3, 0.0, 0.0, 0.0);
  EXPECT_TRUE(gate.ContactsImpossible(w.m, w.d));
}

}  // namespace
}  // namespace tacsim
