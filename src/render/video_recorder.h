// Offscreen video of a run: `tacsim run --video FILE` (live, from the runner's mjData) and
// `tacsim render DIR` (re-rendered from a finished run's log).
//
// Usage from a simulation loop:
//   VideoRecorder rec(model, run_info, options, "out.mp4");
//   ... after each mj_step:  if (rec.WantsFrame(d->time)) rec.AddFrame(d, frame_info);
//   rec.Finish();  // throws if ffmpeg failed
// Rendering reads mjData only (mjv_updateScene), so recording never changes the simulation.
// Frames are due every playback_speed / fps seconds of simulation time; AddFrame renders once and
// writes as many copies as frame slots have passed, so the video's duration is always
// (simulated time) / playback_speed even when the simulation steps coarser than the frame rate.
#ifndef TACSIM_SRC_RENDER_VIDEO_RECORDER_H_
#define TACSIM_SRC_RENDER_VIDEO_RECORDER_H_

#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "src/io/run_info.h"
#include "src/io/video_config.h"
#include "src/yaml/yaml_reader.h"

namespace tacsim::render {

class SceneRenderer;
class CameraRig;
class Decorations;
class FfmpegEncoder;

struct VehicleFrameInfo {
  std::string name;
  std::string mode;
  bool crashed = false;
  double radius_err_pct = std::numeric_limits<double>::quiet_NaN();  // NaN: n/a
  double omega_err_pct = std::numeric_limits<double>::quiet_NaN();   // NaN: n/a
  bool deflected = false;  // the safety layer is changing its setpoint
};

struct FrameInfo {
  double time_s = 0.0;  // simulation time [s]
  std::vector<VehicleFrameInfo> vehicles;
};

// Overlay text of a frame: left column labels, right column values (mjr_overlay's two columns).
void FormatOverlay(const FrameInfo& info, double playback_speed, std::string* left,
                   std::string* right);

class VideoRecorder {
 public:
  // Throws InputError for bad options or names (vehicle body, target body, camera) not in `m`,
  // std::runtime_error if OSMesa or ffmpeg cannot start. `m` must outlive the recorder.
  VideoRecorder(const mjModel* m, const RunInfo& run, const VideoConfig& options,
                const std::string& path);
  ~VideoRecorder();
  VideoRecorder(const VideoRecorder&) = delete;
  VideoRecorder& operator=(const VideoRecorder&) = delete;

  bool WantsFrame(double sim_time_s) const;
  // Renders `d` (read only). Does nothing if no frame is due at info.time_s.
  void AddFrame(const mjData* d, const FrameInfo& info);
  // Flushes and closes the video; throws std::runtime_error if ffmpeg failed. Idempotent.
  void Finish();

  int64_t frames() const { return frames_; }

 private:
  // Number of frame slots due at time t (frame k is due at start + k * speed / fps).
  int64_t SlotsDue(double sim_time_s) const;

  const mjModel* model_;
  VideoConfig options_;
  std::vector<int> vehicle_bodies_;
  int target_body_ = -1;
  std::vector<double> desired_radii_m_;
  std::unique_ptr<SceneRenderer> renderer_;
  std::unique_ptr<CameraRig> camera_;
  std::unique_ptr<Decorations> decorations_;
  std::unique_ptr<FfmpegEncoder> encoder_;
  bool started_ = false;
  double start_time_s_ = 0.0;
  int64_t frames_ = 0;
  bool finished_ = false;
};

}  // namespace tacsim::render

#endif  // TACSIM_SRC_RENDER_VIDEO_RECORDER_H_
