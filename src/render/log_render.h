// `tacsim render DIR`: re-renders a finished run from DIR/scene.xml + log.csv + run_info.json.
//
// For every video frame (simulation time t0 + k * playback_speed / fps) the vehicles' free-joint
// qpos is set from the log (positions linearly interpolated, roll/pitch/yaw interpolated along
// the short arc and turned into a quaternion, R = Rz(yaw) Ry(pitch) Rx(roll)), the target's
// mocap_pos likewise, mj_forward computes the poses, and the frame goes to a VideoRecorder.
#ifndef TACSIM_SRC_RENDER_LOG_RENDER_H_
#define TACSIM_SRC_RENDER_LOG_RENDER_H_

#include <array>
#include <cstdint>
#include <string>

#include "src/render/video_recorder.h"

namespace tacsim::render {

// Unit quaternion (w, x, y, z) of R = Rz(yaw) Ry(pitch) Rx(roll) [rad].
std::array<double, 4> QuatFromRollPitchYaw(double roll_rad, double pitch_rad, double yaw_rad);

// Renders DIR into `out_path` (DIR/video.mp4 if empty). Returns the number of frames written.
// Throws InputError for a missing/malformed run directory, std::runtime_error if encoding fails.
int64_t RenderRunDirectory(const std::string& dir, const VideoConfig& options,
                           const std::string& out_path);

}  // namespace tacsim::render

#endif  // TACSIM_SRC_RENDER_LOG_RENDER_H_
