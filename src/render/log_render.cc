#include "src/render/log_render.h"

#include <mujoco/mujoco.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "src/io/log_table.h"
#include "src/io/run_info.h"
#include "src/common/paths.h"
#include "src/common/error.h"
#include "src/yaml/yaml_reader.h"
#include "src/common/interrupt.h"
#include "src/render/run_series.h"

namespace tacsim::render {
namespace {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

// Angle interpolation along the shorter arc between samples i and i+1 (clamped at the ends).
double InterpolateAngle(const std::vector<double>& t, const std::vector<double>& a, double tq) {
  if (a.empty()) return 0.0;
  if (tq <= t.front()) return a.front();
  if (tq >= t.back()) return a.back();
  const size_t i = SampleAtOrBefore(t, tq);
  const double dt = t[i + 1] - t[i];
  const double w = dt > 0.0 ? (tq - t[i]) / dt : 0.0;
  return a[i] + w * std::remainder(a[i + 1] - a[i], 2.0 * M_PI);
}

// qpos address of the free joint of `body`, or -1.
int FreeJointQpos(const mjModel* m, int body) {
  for (int j = 0; j < m->body_jntnum[body]; ++j) {
    const int jnt = m->body_jntadr[body] + j;
    if (m->jnt_type[jnt] == mjJNT_FREE) return m->jnt_qposadr[jnt];
  }
  return -1;
}

}  // namespace

std::array<double, 4> QuatFromRollPitchYaw(double roll, double pitch, double yaw) {
  // Product qz(yaw) * qy(pitch) * qx(roll) of the half-angle quaternions, expanded.
  const double cr = std::cos(0.5 * roll), sr = std::sin(0.5 * roll);
  const double cp = std::cos(0.5 * pitch), sp = std::sin(0.5 * pitch);
  const double cy = std::cos(0.5 * yaw), sy = std::sin(0.5 * yaw);
  return {cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
          cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy};
}

int64_t RenderRunDirectory(const std::string& dir, const VideoConfig& options,
                           const std::string& out_path) {
  namespace fs = std::filesystem;
  const fs::path root(dir);
  const std::string scene = (root / "scene.xml").string();
  if (!PathExists(scene)) throw InputError(scene + ": missing (not a run directory?)");
  char error[1024] = "";
  std::unique_ptr<mjModel, ModelDeleter> m(mj_loadXML(scene.c_str(), nullptr, error, sizeof(error)));
  if (!m) throw InputError(scene + ": " + error);
  std::unique_ptr<mjData, DataDeleter> d(mj_makeData(m.get()));

  const RunInfo info = LoadRunInfo((root / "run_info.json").string());
  const LogTable log = LogTable::Load((root / "log.csv").string());
  const RunSeries s = BuildRunSeries(log, info);
  if (s.t.empty()) throw InputError((root / "log.csv").string() + ": no rows");

  std::vector<int> qpos_adr;
  for (const auto& v : info.vehicles) {
    const int b = mj_name2id(m.get(), mjOBJ_BODY, v.body.c_str());
    if (b < 0) throw InputError(scene + ": vehicle '" + v.name + "': no body '" + v.body + "'");
    const int adr = FreeJointQpos(m.get(), b);
    if (adr < 0) throw InputError(scene + ": body '" + v.body + "' has no free joint");
    qpos_adr.push_back(adr);
  }
  int target_mocap = -1, target_qpos = -1;
  if (s.has_target()) {
    const int b = mj_name2id(m.get(), mjOBJ_BODY, info.target_body.c_str());
    if (b < 0) throw InputError(scene + ": no target body '" + info.target_body + "'");
    target_mocap = m->body_mocapid[b];
    if (target_mocap < 0) target_qpos = FreeJointQpos(m.get(), b);
    if (target_mocap < 0 && target_qpos < 0) {
      throw InputError(scene + ": target body '" + info.target_body + "' is neither mocap nor free");
    }
  }

  const std::string out = out_path.empty() ? (root / "video.mp4").string() : out_path;
  VideoRecorder recorder(m.get(), info, options, out);
  mj_resetData(m.get(), d.get());
  const double t0 = s.t.front(), t1 = s.t.back();
  for (int64_t k = 0;; ++k) {
    const double t = t0 + static_cast<double>(k) * options.playback_speed / options.fps;
    if (t > t1 + 1e-9) break;
    if (InterruptSignal() != 0) break;  // SIGINT/SIGTERM: a complete, shorter video
    for (size_t i = 0; i < s.vehicles.size(); ++i) {
      const auto& v = s.vehicles[i];
      mjtNum* q = d->qpos + qpos_adr[i];
      q[0] = Interpolate(s.t, v.x, t);
      q[1] = Interpolate(s.t, v.y, t);
      q[2] = Interpolate(s.t, v.z, t);
      const auto quat = QuatFromRollPitchYaw(InterpolateAngle(s.t, v.roll, t),
                                             InterpolateAngle(s.t, v.pitch, t),
                                             InterpolateAngle(s.t, v.yaw, t));
      for (int c = 0; c < 4; ++c) q[3 + c] = quat[c];
    }
    if (s.has_target()) {
      const double p[3] = {Interpolate(s.t, s.target_x, t), Interpolate(s.t, s.target_y, t),
                           Interpolate(s.t, s.target_z, t)};
      mjtNum* dst = target_mocap >= 0 ? d->mocap_pos + 3 * target_mocap : d->qpos + target_qpos;
      for (int c = 0; c < 3; ++c) dst[c] = p[c];
    }
    d->time = t;
    mj_forward(m.get(), d.get());

    FrameInfo frame;
    frame.time_s = t;
    const size_t row = SampleAtOrBefore(s.t, t + 1e-9);
    for (size_t i = 0; i < s.vehicles.size(); ++i) {
      const auto& v = s.vehicles[i];
      VehicleFrameInfo vf;
      vf.name = v.name;
      if (!v.mode.empty()) vf.mode = v.mode[row];
      vf.crashed = !v.crashed.empty() && v.crashed[row] > 0.5;
      vf.deflected = !v.safety_dx.empty() && (v.safety_dx[row] != 0.0 || v.safety_dy[row] != 0.0);
      vf.radius_err_pct = s.RadiusErrPct(i, row);
      vf.omega_err_pct = s.OmegaErrPct(i, row);
      frame.vehicles.push_back(std::move(vf));
    }
    recorder.AddFrame(d.get(), frame);
  }
  recorder.Finish();
  ThrowIfInterrupted(out + ": render stopped after " + std::to_string(recorder.frames()) + " frames (a valid, shorter video)");
  return recorder.frames();
}

}  // namespace tacsim::render
