#include "src/render/video_recorder.h"

#include <algorithm>
#include <cstdio>

#include "src/render/camera_rig.h"
#include "src/render/decorations.h"
#include "src/render/ffmpeg_encoder.h"
#include "src/render/scene_renderer.h"

namespace tacsim::render {

void FormatOverlay(const FrameInfo& info, double playback_speed, std::string* left,
                   std::string* right) {
  char buf[256];
  *left = "time";
  std::snprintf(buf, sizeof(buf), "%.1f s  (x%g)", info.time_s, playback_speed);
  *right = buf;
  auto pct = [](double v) -> std::string {
    if (!std::isfinite(v)) return "  n/a";
    char b[32];
    std::snprintf(b, sizeof(b), "%+5.1f%%", v);
    return b;
  };
  // The error columns only when some vehicle has a reference (hover/formation have none).
  const bool errors = std::any_of(info.vehicles.begin(), info.vehicles.end(), [](const auto& v) {
    return std::isfinite(v.radius_err_pct) || std::isfinite(v.omega_err_pct);
  });
  for (const auto& v : info.vehicles) {
    left->append("\n").append(v.name);
    if (v.crashed) {
      right->append("\nCRASHED");
      continue;
    }
    const std::string label = (v.mode.empty() ? "-" : v.mode) + (v.deflected ? " [yield]" : "");
    const char* mode = label.c_str();
    if (errors) {
      std::snprintf(buf, sizeof(buf), "%-12s r err %s  w err %s", mode,
                    pct(v.radius_err_pct).c_str(), pct(v.omega_err_pct).c_str());
    } else {
      std::snprintf(buf, sizeof(buf), "%s", mode);
    }
    right->append("\n").append(buf);
  }
}

VideoRecorder::VideoRecorder(const mjModel* m, const RunInfo& run, const VideoConfig& options,
                             const std::string& path)
    : model_(m), options_(options) {
  ValidateVideoConfig(options_);
  std::vector<std::string> names;
  for (const auto& v : run.vehicles) {
    const int id = mj_name2id(m, mjOBJ_BODY, v.body.c_str());
    if (id < 0) throw InputError("video: vehicle '" + v.name + "': no body '" + v.body + "'");
    vehicle_bodies_.push_back(id);
    names.push_back(v.name);
    if (std::isfinite(v.desired_radius_m) && v.desired_radius_m > 0.0 &&
        std::find(desired_radii_m_.begin(), desired_radii_m_.end(), v.desired_radius_m) ==
            desired_radii_m_.end()) {
      desired_radii_m_.push_back(v.desired_radius_m);
    }
  }
  if (run.has_target) {
    target_body_ = mj_name2id(m, mjOBJ_BODY, run.target_body.c_str());
    if (target_body_ < 0) throw InputError("video: no target body '" + run.target_body + "'");
  }
  DecorationOptions deco;
  deco.trails = options_.trails;
  deco.trail_length_s = options_.trail_length_s;
  deco.radii = options_.radii;
  deco.sensing_radius_m = run.sensing_radius_m;
  deco.comms_radius_m = run.comms_radius_m;
  if (run.has_target) deco.desired_radii_m = desired_radii_m_;
  // Line width grows with the video height so trails stay visible at 1080p.
  deco.line_width_px = std::max(1.5, options_.height / 240.0);
  decorations_ = std::make_unique<Decorations>(static_cast<int>(names.size()), deco);
  camera_ = std::make_unique<CameraRig>(m, options_.camera, names,
                                        static_cast<double>(options_.width) / options_.height);
  renderer_ = std::make_unique<SceneRenderer>(m, options_.width, options_.height,
                                              decorations_->MaxGeoms());
  EncoderOptions enc;
  enc.width = options_.width;
  enc.height = options_.height;
  enc.fps = options_.fps;
  enc.preset = options_.preset;
  enc.crf = options_.crf;
  encoder_ = std::make_unique<FfmpegEncoder>(path, enc);
}

VideoRecorder::~VideoRecorder() {
  try {
    Finish();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "warning: %s\n", e.what());
  }
}

int64_t VideoRecorder::SlotsDue(double t) const {
  if (!started_) return 1;
  // Slot k is due at start + k * speed / fps; the 1e-6 slot tolerance absorbs the round-off of
  // accumulated time steps (t = 0.1 reached as 0.09999999).
  const double slots = (t - start_time_s_) * options_.fps / options_.playback_speed;
  return static_cast<int64_t>(std::floor(slots + 1e-6)) + 1;
}

bool VideoRecorder::WantsFrame(double sim_time_s) const {
  return !finished_ && SlotsDue(sim_time_s) > frames_;
}

void VideoRecorder::AddFrame(const mjData* d, const FrameInfo& info) {
  if (!WantsFrame(info.time_s)) return;
  if (!started_) {
    started_ = true;
    start_time_s_ = info.time_s;
  }
  const int64_t copies = SlotsDue(info.time_s) - frames_;
  std::vector<Point3> vehicles;
  vehicles.reserve(vehicle_bodies_.size());
  for (int b : vehicle_bodies_) {
    vehicles.push_back({d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]});
  }
  Point3 target{0, 0, 0};
  std::vector<Point3> extra;
  if (target_body_ >= 0) {
    target = {d->xpos[3 * target_body_], d->xpos[3 * target_body_ + 1],
              d->xpos[3 * target_body_ + 2]};
    extra.push_back(target);
    for (double r : desired_radii_m_) {
      extra.push_back({target[0] - r, target[1] - r, target[2]});
      extra.push_back({target[0] + r, target[1] + r, target[2]});
    }
  }
  decorations_->Record(info.time_s, vehicles);
  std::vector<bool> marked;
  for (const auto& v : info.vehicles) marked.push_back(v.deflected);
  decorations_->SetMarked(std::move(marked));
  camera_->Update(vehicles, extra, static_cast<double>(frames_) / options_.fps);
  renderer_->UpdateScene(d, camera_->camera());
  decorations_->AddTo(renderer_->scene(), vehicles, target_body_ >= 0 ? &target : nullptr);
  std::string left, right;
  if (options_.overlay) FormatOverlay(info, options_.playback_speed, &left, &right);
  std::vector<uint8_t>* frame = encoder_->AcquireFrame();
  if (frame == nullptr) {
    Finish();  // throws with ffmpeg's exit status
    return;
  }
  renderer_->RenderAndRead(left, right, frame->data());
  encoder_->SubmitFrame(frame, static_cast<int>(copies));
  frames_ += copies;
}

void VideoRecorder::Finish() {
  if (finished_) return;
  finished_ = true;
  encoder_->Finish();
}

}  // namespace tacsim::render
