#include "src/io/video_config.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace tacsim {
namespace {

// libx264's presets (x264 --fullhelp), fastest first.
const std::vector<std::string> kX264Presets = {"ultrafast", "superfast", "veryfast", "faster",
                                               "fast",      "medium",    "slow",     "slower",
                                               "veryslow"};

}  // namespace

VideoConfig ReadVideoConfig(YamlMap& map) {
  VideoConfig o;
  o.width = map.Integer("width", o.width, Range::Closed(16, 7680));
  o.height = map.Integer("height", o.height, Range::Closed(16, 4320));
  o.fps = map.Number("fps", o.fps, Range::Closed(1.0, 240.0));
  o.playback_speed = map.Number("playback_speed", o.playback_speed, Range::Positive());
  o.camera = map.String("camera", o.camera);
  o.trails = map.Bool("trails", o.trails);
  o.radii = map.Bool("radii", o.radii);
  o.overlay = map.Bool("overlay", o.overlay);
  o.trail_length_s = map.Number("trail_length_s", o.trail_length_s, Range::Positive());
  o.preset = map.String("preset", o.preset, kX264Presets);
  o.crf = map.Integer("crf", o.crf, Range::Closed(0, 51));
  if (o.width % 2 != 0) map.Fail("width", "must be even (yuv420p), got " + std::to_string(o.width));
  if (o.height % 2 != 0) {
    map.Fail("height", "must be even (yuv420p), got " + std::to_string(o.height));
  }
  map.Finish();
  return o;
}

void ValidateVideoConfig(const VideoConfig& o) {
  auto bad = [](const std::string& what) { throw InputError("video option " + what); };
  if (o.width < 16 || o.width > 7680 || o.width % 2) {
    bad("width: must be even in [16, 7680], got " + std::to_string(o.width));
  }
  if (o.height < 16 || o.height > 4320 || o.height % 2) {
    bad("height: must be even in [16, 4320], got " + std::to_string(o.height));
  }
  if (!(o.fps >= 1.0 && o.fps <= 240.0)) bad("fps: must be in [1, 240], got " + std::to_string(o.fps));
  if (!(o.playback_speed > 0.0) || !std::isfinite(o.playback_speed)) {
    bad("playback_speed: must be > 0, got " + std::to_string(o.playback_speed));
  }
  if (!(o.trail_length_s > 0.0)) bad("trail_length_s: must be > 0");
  if (o.crf < 0 || o.crf > 51) bad("crf: must be in [0, 51]");
  if (std::find(kX264Presets.begin(), kX264Presets.end(), o.preset) == kX264Presets.end()) {
    bad("preset: '" + o.preset + "' is not a libx264 preset (ultrafast ... veryslow)");
  }
}

}  // namespace tacsim
