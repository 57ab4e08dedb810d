// How a run is filmed: `tacsim run --video FILE` and `tacsim render DIR` (src/render). The
// scenario's `video:` section (read by ReadVideoConfig when the scenario is loaded, kept in the
// run's run_info.json) gives the defaults; the commands' flags override them one by one.
#ifndef TACSIM_SRC_IO_VIDEO_CONFIG_H_
#define TACSIM_SRC_IO_VIDEO_CONFIG_H_

#include <string>

#include "src/yaml/yaml_reader.h"

namespace tacsim {

struct VideoConfig {
  int width = 1280;              // [px], even
  int height = 720;              // [px], even
  double fps = 30.0;             // [frames/s] of the video
  double playback_speed = 1.0;   // simulated seconds per video second
  std::string camera = "top";    // top | orbit | chase | chase:NAME | MJCF camera name
  bool trails = true;
  bool radii = true;
  bool overlay = true;
  double trail_length_s = 30.0;  // [s] simulated time covered by a trail
  std::string preset = "veryfast";  // libx264 preset
  int crf = 23;                     // libx264 quality (0..51)
};

// Reads a `video:` map: width, height, fps, playback_speed, camera, trails, radii, overlay,
// trail_length_s, preset, crf (all optional, defaults above). Calls map.Finish().
VideoConfig ReadVideoConfig(YamlMap& map);
// Throws InputError if a value is out of range (odd size, fps <= 0, ...).
void ValidateVideoConfig(const VideoConfig& config);

}  // namespace tacsim

#endif  // TACSIM_SRC_IO_VIDEO_CONFIG_H_
