// VideoRecorder end to end: frames rendered offscreen, encoded by ffmpeg, then inspected by
// ffprobe and decoded by ffmpeg (independent tools) for count, size, duration and content.
#include "src/render/video_recorder.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <memory>

#include "tests/render/render_test_util.h"

namespace tacsim::render {
namespace {

using testing::CircleForce;
using testing::StartCircle;

constexpr double kOmega = 1.0;  // [rad/s] of the test motion: ~57 deg per simulated second

FrameInfo Info(const mjData* d) {
  FrameInfo f;
  f.time_s = d->time;
  for (int i = 0; i < 3; ++i) {
    f.vehicles.push_back({"uav" + std::to_string(i), "encircle", false, 1.5, -2.0});
  }
  return f;
}

// Simulates `steps` physics steps of the circling scene, recording if `rec` is given.
void Simulate(const mjModel* m, mjData* d, int steps, VideoRecorder* rec) {
  StartCircle(m, d, kOmega);
  mj_forward(m, d);
  for (int k = 0; k < steps; ++k) {
    if (rec != nullptr && rec->WantsFrame(d->time)) rec->AddFrame(d, Info(d));
    CircleForce(m, d, kOmega);
    mj_step(m, d);
  }
}

// Each test gets its own temp dir with the scene loaded and one mjData.
class VideoRecorderTest : public testing::SceneTest {};

VideoConfig SmallOptions() {
  VideoConfig o;
  o.width = 160;
  o.height = 120;
  o.fps = 10;
  return o;
}

TEST_F(VideoRecorderTest, FrameCountSizeAndDurationMatchTheSimulatedTime) {
  const std::string video = tmp_ + "/v.mp4";
  {
    VideoRecorder rec(m_, testing::SceneRunInfo(), SmallOptions(), video);
    // 500 steps of 2 ms: frames at t = 0, 0.1, ..., 0.9 s (t stops at 0.998 s) -> 10 frames.
    Simulate(m_, d_, 500, &rec);
    rec.Finish();
    EXPECT_EQ(rec.frames(), 10);
  }
  auto p = testing::Probe(video, tmp_);
  EXPECT_EQ(p["codec_name"], "h264");
  EXPECT_EQ(p["pix_fmt"], "yuv420p");
  EXPECT_EQ(p["width"], "160");
  EXPECT_EQ(p["height"], "120");
  EXPECT_EQ(p["nb_read_frames"], "10");
  EXPECT_NEAR(std::stod(p["duration"]), 1.0, 0.05);  // 10 frames at 10 fps

  // Frames are not blank and change as the bodies move (~1 rad of arc over the clip).
  auto frames = testing::DecodeFrames(video, tmp_, 160, 120);
  ASSERT_EQ(frames.size(), 10u);
  for (const auto& f : frames) EXPECT_GT(testing::StdDev(f), 10.0);
  EXPECT_GT(testing::MeanAbsDiff(frames.front(), frames.back()), 1.0);
  EXPECT_GT(testing::MeanAbsDiff(frames[4], frames[5]), 0.05);
}

TEST_F(VideoRecorderTest, PlaybackSpeedAndCoarseStepsKeepTheVideoClock) {
  VideoConfig o = SmallOptions();
  o.playback_speed = 4.0;  // 4 s of simulation per video second
  {
    VideoRecorder rec(m_, testing::SceneRunInfo(), o, tmp_ + "/fast.mp4");
    // 2000 steps of 2 ms = 4 s simulated (last t 3.998 s) -> video of 1 s at 10 fps.
    Simulate(m_, d_, 2000, &rec);
    rec.Finish();
    EXPECT_EQ(rec.frames(), 10);
  }
  EXPECT_EQ(testing::Probe(tmp_ + "/fast.mp4", tmp_)["nb_read_frames"], "10");

  // A frame slot every 0.1 s but a call only every 0.25 s: the recorder repeats frames so the
  // clip still lasts (simulated time) / speed. Calls at 0, 0.25, ..., 0.75 -> slots 0..7.
  {
    VideoRecorder rec(m_, testing::SceneRunInfo(), SmallOptions(), tmp_ + "/coarse.mp4");
    FrameInfo info = Info(d_);
    for (double t : {0.0, 0.25, 0.5, 0.75}) {
      info.time_s = t;
      ASSERT_TRUE(rec.WantsFrame(t));
      rec.AddFrame(d_, info);
      EXPECT_FALSE(rec.WantsFrame(t));
    }
    rec.Finish();
    EXPECT_EQ(rec.frames(), 8);
  }
  EXPECT_EQ(testing::Probe(tmp_ + "/coarse.mp4", tmp_)["nb_read_frames"], "8");
}

TEST_F(VideoRecorderTest, RecordingDoesNotChangeTheSimulation) {
  mjData* plain = mj_makeData(m_);
  mjData* recorded = mj_makeData(m_);
  Simulate(m_, plain, 300, nullptr);
  {
    VideoConfig o = SmallOptions();
    o.fps = 30;
    VideoRecorder rec(m_, testing::SceneRunInfo(), o, tmp_ + "/d.mp4");
    Simulate(m_, recorded, 300, &rec);
    rec.Finish();
    EXPECT_GT(rec.frames(), 10);
  }
  EXPECT_EQ(std::memcmp(plain->qpos, recorded->qpos, sizeof(mjtNum) * m_->nq), 0);
  EXPECT_EQ(std::memcmp(plain->qvel, recorded->qvel, sizeof(mjtNum) * m_->nv), 0);
  EXPECT_EQ(plain->time, recorded->time);
  mj_deleteData(plain);
  mj_deleteData(recorded);
}

TEST_F(VideoRecorderTest, RejectsBadOptionsAndNames) {
  VideoConfig odd = SmallOptions();
  odd.width = 161;
  EXPECT_THROW(VideoRecorder(m_, testing::SceneRunInfo(), odd, tmp_ + "/x.mp4"), InputError);
  VideoConfig cam = SmallOptions();
  cam.camera = "nosuchcam";
  EXPECT_THROW(VideoRecorder(m_, testing::SceneRunInfo(), cam, tmp_ + "/x.mp4"), InputError);
  cam.camera = "chase:uav9";
  EXPECT_THROW(VideoRecorder(m_, testing::SceneRunInfo(), cam, tmp_ + "/x.mp4"), InputError);
  RunInfo info = testing::SceneRunInfo();
  info.vehicles[1].body = "missing";
  EXPECT_THROW(VideoRecorder(m_, info, SmallOptions(), tmp_ + "/x.mp4"), InputError);
}

TEST_F(VideoRecorderTest, FfmpegFailureIsReported) {
  mj_forward(m_, d_);
  // ffmpeg cannot create a file in a missing directory: it exits non-zero.
  VideoRecorder rec(m_, testing::SceneRunInfo(), SmallOptions(), tmp_ + "/no/such/dir/v.mp4");
  EXPECT_THROW(
      {
        for (int k = 0; k < 20; ++k) {
          FrameInfo info = Info(d_);
          info.time_s = 0.1 * k;
          rec.AddFrame(d_, info);
        }
        rec.Finish();
      },
      std::runtime_error);
}

TEST(VideoOverlayTest, ListsTimeModesAndErrors) {
  FrameInfo f;
  f.time_s = 12.34;
  f.vehicles.push_back({"uav1", "encircle", false, 2.5, std::nan("")});
  f.vehicles.push_back({"uav2", "formation", true, 0.0, 0.0});
  std::string left, right;
  FormatOverlay(f, 10.0, &left, &right);
  EXPECT_EQ(left, "time\nuav1\nuav2");
  EXPECT_NE(right.find("12.3 s"), std::string::npos);
  EXPECT_NE(right.find("x10"), std::string::npos);
  EXPECT_NE(right.find("encircle"), std::string::npos);
  EXPECT_NE(right.find("+2.5%"), std::string::npos);
  EXPECT_NE(right.find("n/a"), std::string::npos);
  EXPECT_NE(right.find("CRASHED"), std::string::npos);
}

TEST(VideoOverlayTest, TagsVehiclesTheSafetyLayerDeflects) {
  FrameInfo f;
  f.vehicles.push_back({"uav1", "waypoints", false, std::nan(""), std::nan(""), true});
  f.vehicles.push_back({"uav2", "waypoints", false, std::nan(""), std::nan(""), false});
  std::string left, right;
  FormatOverlay(f, 1.0, &left, &right);
  const auto first = right.find("waypoints [yield]");
  ASSERT_NE(first, std::string::npos);
  EXPECT_EQ(right.find("[yield]", first + 17), std::string::npos);  // only uav1
}

}  // namespace
}  // namespace tacsim::render
