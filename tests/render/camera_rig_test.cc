// The free video cameras of src/render/camera_rig.h against hand-computed geometry: MuJoCo places
// a free camera at lookat - distance * (cos el cos az, cos el sin az, sin el) [deg] looking along
// that direction; the eye position is read back from MuJoCo's own camera (mjv_updateCamera), so
// the test checks what is rendered, not the rig's member variables. Then a rendered frame of
// each camera, decoded by ffmpeg: not empty, and the chased vehicle at the image centre.
#include "src/render/camera_rig.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "src/render/video_recorder.h"
#include "tests/render/render_test_util.h"

namespace tacsim::render {
namespace {

using Vec = Eigen::Vector3d;

constexpr double kDeg = std::numbers::pi / 180.0;

// The eye position and viewing direction MuJoCo derives from the rig's camera.
struct Eye {
  Vec pos, forward;
};
Eye MujocoEye(const mjModel* m, mjData* d, CameraRig* rig) {
  mjvScene scn;
  mjv_defaultScene(&scn);
  mjv_makeScene(m, &scn, 100);
  mjv_updateCamera(m, d, rig->camera(), &scn);
  mjtNum head[3], fwd[3], up[3];
  mjv_cameraInModel(head, fwd, up, &scn);
  mjv_freeScene(&scn);
  return {Vec(head[0], head[1], head[2]), Vec(fwd[0], fwd[1], fwd[2])};
}

// Viewing direction of a free camera at azimuth / elevation [deg].
Vec Forward(double az_deg, double el_deg) {
  return Vec(std::cos(el_deg * kDeg) * std::cos(az_deg * kDeg), std::cos(el_deg * kDeg) * std::sin(az_deg * kDeg),
             std::sin(el_deg * kDeg));
}

Vec V(const Point3& p) { return Vec(p[0], p[1], p[2]); }

class CameraRigTest : public testing::SceneTest {
 protected:
  const std::vector<std::string> names_{"uav0", "uav1", "uav2"};
};

// Orbit: the team's bounding box (three vehicles at 1 m on a 2 m circle, target at 0.2 m) is
// x [-1, 2], y [-sqrt 3, sqrt 3], z [0.2, 1]: look at its centre (0.5, 0, 0.6), from 35 deg above,
// turning 360 deg per orbit_period_s of video, far enough that every point is in the view.
TEST_F(CameraRigTest, OrbitCirclesTheTeamAtItsPeriodAndKeepsEveryoneInView) {
  CameraRig rig(m_, "orbit", names_, 4.0 / 3.0);
  rig.orbit_period_s = 40.0;
  const std::vector<Point3> team = {{2, 0, 1}, {-1, std::sqrt(3.0), 1}, {-1, -std::sqrt(3.0), 1}};
  const std::vector<Point3> extra = {{0, 0, 0.2}};
  const Vec centre(0.5, 0, 0.6);
  const double fovy_deg = m_->vis.global.fovy;
  double d0 = -1;
  for (int k = 0; k <= 400; ++k) {  // 10 fps for 40 s of video: one full orbit
    const double t = 0.1 * k;
    rig.Update(team, extra, t);
    if (k % 50 != 0) continue;
    SCOPED_TRACE("t " + std::to_string(t));
    const Eye e = MujocoEye(m_, d_, &rig);
    const double az = 90.0 + 9.0 * t;  // 360 deg / 40 s
    const Vec fwd = Forward(az, -35.0);
    EXPECT_LT((e.forward - fwd).norm(), 1e-5);
    const double dist = (centre - e.pos).norm();
    if (d0 < 0) d0 = dist;
    EXPECT_NEAR(dist, d0, 1e-4);  // the team does not move: neither does the fit
    EXPECT_LT((e.pos - (centre - dist * fwd)).norm(), 1e-4);
    EXPECT_NEAR(e.pos.z() - centre.z(), dist * std::sin(35.0 * kDeg), 1e-4);
    // Every point inside the vertical field of view (so inside the wider horizontal one too),
    // with the rig's 15 % margin on the bounding sphere it fits.
    for (const auto& p : {team[0], team[1], team[2], extra[0]}) {
      const Vec to = V(p) - e.pos;
      const double off_axis_deg = std::acos(to.normalized().dot(e.forward)) / kDeg;
      EXPECT_LT(off_axis_deg, 0.5 * fovy_deg / 1.1) << p[0] << "," << p[1];
    }
  }
  // At t = 0 (az 90 deg) the camera looks along +y; half way round (t = 20 s, az 270 deg) along
  // -y, from the +y side.
  CameraRig half(m_, "orbit", names_, 4.0 / 3.0);
  half.Update(team, extra, 20.0);
  const Eye e = MujocoEye(m_, d_, &half);
  EXPECT_GT(e.pos.y(), centre.y() + 0.5 * d0);
  EXPECT_NEAR(e.pos.x(), centre.x(), 1e-4);
  EXPECT_LT(e.forward.y(), -0.8);
}

// The re-fit is first order in video time: after the team jumps by 1 m, the camera's look-at
// point has covered 1 - exp(-t / smooth_s) of the jump t seconds later.
TEST_F(CameraRigTest, OrbitReFitsWithTheSmoothingTimeConstant) {
  CameraRig rig(m_, "orbit", names_, 4.0 / 3.0);
  rig.smooth_s = 0.5;
  std::vector<Point3> team = {{2, 0, 1}, {-1, std::sqrt(3.0), 1}, {-1, -std::sqrt(3.0), 1}};
  rig.Update(team, {}, 0.0);
  const Vec before(0.5, 0, 1);
  for (auto& p : team) p[0] += 1.0;
  for (int k = 1; k <= 10; ++k) {
    rig.Update(team, {}, 0.1 * k);
    const double covered = rig.camera()->lookat[0] - before.x();
    EXPECT_NEAR(covered, 1.0 - std::exp(-0.1 * k / 0.5), 1e-9) << k;
  }
}

// Chase: 3 m from the vehicle, 25 deg above it, behind it on its line of travel. A vehicle flying
// straight at 30 deg: the heading converges (time constant 4 smooth_s), and the look-at point
// trails the vehicle by the first-order filter's ramp lag v dt b / (1 - b), b = exp(-dt/smooth_s).
TEST_F(CameraRigTest, ChaseSitsBehindAndAboveTheVehicleOnItsLineOfTravel) {
  const Vec dir(std::cos(30 * kDeg), std::sin(30 * kDeg), 0);
  const double speed = 0.5, dt = 0.1;
  for (const double smooth : {0.0, 0.5}) {
    SCOPED_TRACE("smooth_s " + std::to_string(smooth));
    CameraRig rig(m_, "chase:uav1", names_, 4.0 / 3.0);  // the second vehicle is chased
    rig.smooth_s = smooth;
    Vec p;
    for (int k = 0; k <= 300; ++k) {  // 30 s of video
      p = Vec(0.3, -0.2, 1.0) + speed * dt * k * dir;
      rig.Update({{9, 9, 1}, {p.x(), p.y(), p.z()}, {-9, 9, 1}}, {{0, 0, 0}}, dt * k);
    }
    const Eye e = MujocoEye(m_, d_, &rig);
    const double b = std::exp(-dt / std::max(1e-6, smooth));
    const double lag = speed * dt * b / (1.0 - b);
    const Vec lookat = p - lag * dir;
    const Vec expected = lookat - 3.0 * Forward(30.0, -25.0);
    EXPECT_LT((e.pos - expected).norm(), 1e-4) << e.pos.transpose() << " vs " << expected.transpose();
    const Vec rel = e.pos - p;
    EXPECT_NEAR(rel.dot(dir), -(lag + 3.0 * std::cos(25 * kDeg)), 1e-4);  // behind
    EXPECT_NEAR(rel.z(), 3.0 * std::sin(25 * kDeg), 1e-4);              // above
    EXPECT_NEAR(rel.dot(Vec(-dir.y(), dir.x(), 0)), 0.0, 1e-4);           // on its line
    EXPECT_GT(e.forward.dot((p - e.pos).normalized()), std::cos(5 * kDeg));  // facing it
  }
}

// One rendered frame per camera, through the whole video pipeline (decorations and overlay off):
// not empty, and for the chase camera the chased, stationary red vehicle fills the image centre.
TEST_F(CameraRigTest, RenderedFramesAreNotEmptyAndTheChasedVehicleIsCentred) {
  for (const char* name : {"orbit", "chase:uav0"}) {
    const std::string cam = name;
    SCOPED_TRACE(cam);
    VideoConfig o;
    o.width = 160;
    o.height = 120;
    o.fps = 10;
    o.camera = cam;
    o.trails = o.radii = o.overlay = false;
    const std::string video = tmp_ + "/" + cam.substr(0, 5) + ".mp4";
    {
      VideoRecorder rec(m_, testing::SceneRunInfo(), o, video);
      rec.AddFrame(d_, FrameInfo{});
      rec.Finish();
    }
    const auto frames = testing::DecodeFrames(video, tmp_, 160, 120);
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_GT(testing::StdDev(frames.back()), 10.0);
    if (cam == "orbit") continue;
    // uav0's box is rgba (0.9, 0.2, 0.2): the 5 x 5 pixels at the centre are red-dominated.
    for (int y = 58; y < 63; ++y) {
      for (int x = 78; x < 83; ++x) {
        const uint8_t* px = &frames.back()[3 * (y * 160 + x)];
        EXPECT_GT(px[0], px[1] + 40) << x << "," << y;
        EXPECT_GT(px[0], px[2] + 40) << x << "," << y;
      }
    }
  }
}

}  // namespace
}  // namespace tacsim::render
