// `tacsim run --video` on the real runner: recording leaves the simulation bit-identical, and the
// video has one frame per slot of the run.
#include "src/render/run_video.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>

#include "controllers/registry.h"
#include "src/io/scenario.h"
#include "tests/render/render_test_util.h"

namespace tacsim::render {
namespace {

TEST(RunVideoTest, RecordingTheRunnerDoesNotChangeItsResult) {
  const std::string tmp = testing::MakeTempDir("runvideo");
  const Scenario sc =
      LoadScenario(std::string(TACSIM_SOURCE_DIR) + "/scenes/hover.yaml", {"duration_s=1", "flight.takeoff_s=0.5"});
  Simulation plain(sc, MakeTactic);
  plain.Run();
  Simulation recorded(sc, MakeTactic);
  VideoConfig o;
  o.width = 160;
  o.height = 120;
  o.fps = 10;
  auto finish = AttachVideo(recorded, o, tmp + "/run.mp4");
  recorded.Run();
  finish();
  const mjModel* m = plain.model();
  ASSERT_EQ(m->nq, recorded.model()->nq);
  EXPECT_EQ(std::memcmp(plain.data()->qpos, recorded.data()->qpos, sizeof(mjtNum) * m->nq), 0);
  EXPECT_EQ(std::memcmp(plain.data()->qvel, recorded.data()->qvel, sizeof(mjtNum) * m->nv), 0);
  EXPECT_EQ(std::memcmp(plain.data()->act, recorded.data()->act, sizeof(mjtNum) * m->na), 0);
  // Frames at t = 0, 0.1, ..., 1.0 s.
  EXPECT_EQ(testing::Probe(tmp + "/run.mp4", tmp)["nb_read_frames"], "11");
}

}  // namespace
}  // namespace tacsim::render
