// Re-rendering a finished run from its directory, and the Euler -> quaternion convention it uses.
#include "src/render/log_render.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include "tests/render/render_test_util.h"

namespace tacsim::render {
namespace {

// R = Rz(yaw) Ry(pitch) Rx(roll) built from elementary rotation matrices (independent of the
// quaternion formula) against MuJoCo's mju_quat2Mat of our quaternion.
TEST(QuatFromRollPitchYawTest, MatchesRzRyRxProduct) {
  for (const auto& [r, p, y] : std::vector<std::array<double, 3>>{
           {0.3, -0.2, 1.1}, {0, 0, 0}, {-1.0, 0.7, -2.9}, {0.1, 1.4, 3.0}}) {
    const double rx[9] = {1, 0, 0, 0, std::cos(r), -std::sin(r), 0, std::sin(r), std::cos(r)};
    const double ry[9] = {std::cos(p), 0, std::sin(p), 0, 1, 0, -std::sin(p), 0, std::cos(p)};
    const double rz[9] = {std::cos(y), -std::sin(y), 0, std::sin(y), std::cos(y), 0, 0, 0, 1};
    double zy[9], zyx[9];
    mju_mulMatMat(zy, rz, ry, 3, 3, 3);
    mju_mulMatMat(zyx, zy, rx, 3, 3, 3);
    const auto q = QuatFromRollPitchYaw(r, p, y);
    const double qa[4] = {q[0], q[1], q[2], q[3]};
    double mat[9];
    mju_quat2Mat(mat, qa);
    for (int k = 0; k < 9; ++k) EXPECT_NEAR(mat[k], zyx[k], 1e-12) << "element " << k;
  }
}

TEST(RenderRunDirectoryTest, VideoLastsTheRunDividedByTheSpeed) {
  const std::string dir = testing::MakeTempDir("logrender");
  testing::WriteSyntheticRun(dir, 4.0, false);
  VideoConfig o;
  o.width = 160;
  o.height = 120;
  o.fps = 5;
  o.playback_speed = 2.0;  // 4 s of log -> 2 s of video: frames at t = 0, 0.4, ..., 4.0 -> 11
  const int64_t frames = RenderRunDirectory(dir, o, "");
  EXPECT_EQ(frames, 11);
  auto p = testing::Probe(dir + "/video.mp4", dir);
  EXPECT_EQ(p["nb_read_frames"], "11");
  EXPECT_EQ(p["width"], "160");
  EXPECT_NEAR(std::stod(p["duration"]), 11.0 / 5.0, 0.05);
  auto decoded = testing::DecodeFrames(dir + "/video.mp4", dir, 160, 120);
  ASSERT_EQ(decoded.size(), 11u);
  EXPECT_GT(testing::StdDev(decoded[0]), 10.0);
  EXPECT_GT(testing::MeanAbsDiff(decoded.front(), decoded.back()), 1.0);
}

TEST(RenderRunDirectoryTest, MissingDirectoryIsBadInput) {
  EXPECT_THROW(RenderRunDirectory("/nonexistent/run", VideoConfig{}, ""), InputError);
}

}  // namespace
}  // namespace tacsim::render
