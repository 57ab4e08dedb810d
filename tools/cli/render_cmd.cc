// `tacsim render DIR`: re-renders a finished run as an H.264 video (see src/render/README.md).
#include <cstdio>
#include <memory>
#include <string>

#include "src/io/run_info.h"
#include "src/render/log_render.h"
#include "src/common/interrupt.h"
#include "tools/cli/commands.h"

namespace tacsim::cli {

void AddRenderCommand(CLI::App& app) {
  struct Args {
    std::string dir, out;
    VideoFlags video;
    bool no_trails = false, no_radii = false, no_overlay = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Re-render a finished run (DIR/scene.xml + log.csv + run_info.json) as MP4");
  cmd->add_option("dir", args->dir, "Run directory")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--out,-o", args->out, "Output video (default DIR/video.mp4)");
  // Defaults: the run's `video:` section (run_info.json, from its scenario), else the values shown.
  VideoFlags& v = args->video;
  v.Add(cmd, "--width", &VideoConfig::width, "Frame width [px] (even; default: the run's video.width)");
  v.Add(cmd, "--height", &VideoConfig::height, "Frame height [px] (even)");
  v.Add(cmd, "--fps", &VideoConfig::fps, "Video frame rate [1/s]");
  v.Add(cmd, "--speed", &VideoConfig::playback_speed, "Playback speed: simulated seconds per video second");
  v.Add(cmd, "--camera", &VideoConfig::camera, "top | orbit | chase | chase:NAME | an MJCF camera name");
  v.Add(cmd, "--trail", &VideoConfig::trail_length_s, "Trail length [s of simulation]");
  v.Add(cmd, "--preset", &VideoConfig::preset, "libx264 preset");
  v.Add(cmd, "--crf", &VideoConfig::crf, "libx264 quality (0..51, lower is better)");
  cmd->add_flag("--no-trails", args->no_trails, "Do not draw trails");
  cmd->add_flag("--no-radii", args->no_radii, "Do not draw sensing/comms/desired circles");
  cmd->add_flag("--no-overlay", args->no_overlay, "Do not print the text overlay");
  cmd->callback([args] {
    InstallInterruptHandlers();
    const RunInfo run = LoadRunInfo(args->dir + "/run_info.json");
    VideoConfig video = args->video.Over(run.video.value_or(VideoConfig{}));
    if (args->no_trails) video.trails = false;
    if (args->no_radii) video.radii = false;
    if (args->no_overlay) video.overlay = false;
    const int64_t frames = render::RenderRunDirectory(args->dir, video, args->out);
    std::printf("%lld frames -> %s\n", static_cast<long long>(frames),
                (args->out.empty() ? args->dir + "/video.mp4" : args->out).c_str());
  });
}

}  // namespace tacsim::cli
