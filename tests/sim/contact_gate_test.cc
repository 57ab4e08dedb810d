// The contact gate against MuJoCo's own collision detection: whenever the gate says a step cannot
// have a contact, mj_collision (contacts on) finds none, over random poses around the floor.
#include "src/sim/contact_gate.h"

#include <gtest/gtest.h>

#include <random>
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
