// Glue between the runner (src/sim) and the VideoRecorder for `tacsim run --video FILE`.
#ifndef TACSIM_SRC_RENDER_RUN_VIDEO_H_
#define TACSIM_SRC_RENDER_RUN_VIDEO_H_

#include <functional>
#include <string>

#include "src/render/video_recorder.h"
#include "src/sim/simulation.h"

namespace tacsim::render {

// The overlay data of the simulation's current state: each vehicle's mode and crash flag, and
// while it encircles, its radius / angular-velocity errors graded like metrics.json: the true
// state about the true target (src/sim/metrics.h's PolarAbout) against the circle its tactic
// reports (src/tactic/report.h). `info` is not needed any more and kept for callers.
FrameInfo FrameInfoOf(const Simulation& sim, const RunInfo& info);

// Adds a step observer to `sim` that records a video into `path`; returns the finisher to call
// after the run (it throws std::runtime_error if ffmpeg failed). Rendering reads the simulation
// only. Throws InputError for bad options, std::runtime_error if OSMesa/ffmpeg cannot start.
std::function<void()> AttachVideo(Simulation& sim, const VideoConfig& options,
                                  const std::string& path);

}  // namespace tacsim::render

#endif  // TACSIM_SRC_RENDER_RUN_VIDEO_H_
