#include "src/io/run_info.h"

#include "src/io/json.h"
#include "src/common/error.h"

namespace tacsim {

namespace {

RunInfo FromJson(const JsonValue& root, const std::string& path) {
  if (!root.IsObject()) throw InputError({path}, "expected a JSON object");
  auto need_string = [&](const JsonValue& obj, const std::string& key, const std::string& where) {
    auto v = obj.StringAt(key);
    if (!v) throw InputError({path, 0, 0, where + key}, "expected a string");
    return *v;
  };
  const double kNaN = std::numeric_limits<double>::quiet_NaN();
  RunInfo info;
  info.scenario = root.StringAt("scenario").value_or("");
  info.duration_s = root.NumberAt("duration_s").value_or(0.0);
  info.tactic_start_s = root.NumberAt("tactic_start_s").value_or(0.0);
  info.has_target = root.BoolAt("has_target").value_or(false);
  info.target_body = root.StringAt("target_body").value_or("");
  info.sensing_radius_m = root.NumberAt("sensing_radius_m").value_or(kNaN);
  info.comms_radius_m = root.NumberAt("comms_radius_m").value_or(kNaN);
  if (info.has_target && info.target_body.empty()) {
    throw InputError({path, 0, 0, "target_body"}, "required when has_target is true");
  }
  const JsonValue* vehicles = root.Find("vehicles");
  if (vehicles == nullptr || !vehicles->IsArray()) {
    throw InputError({path, 0, 0, "vehicles"}, "expected an array");
  }
  for (size_t i = 0; i < vehicles->items().size(); ++i) {
    const JsonValue& v = vehicles->items()[i];
    const std::string where = "vehicles." + std::to_string(i) + ".";
    if (!v.IsObject()) throw InputError({path, 0, 0, where}, "expected an object");
    RunVehicleInfo vi;
    vi.name = need_string(v, "name", where);
    vi.body = need_string(v, "body", where);
    vi.tactic = v.StringAt("tactic").value_or("");
    vi.desired_radius_m = v.NumberAt("desired_radius_m").value_or(kNaN);
    vi.desired_omega_radps = v.NumberAt("desired_omega_radps").value_or(kNaN);
    info.vehicles.push_back(std::move(vi));
  }
  if (const JsonValue* v = root.Find("video")) {
    if (!v->IsObject()) throw InputError({path, 0, 0, "video"}, "expected an object");
    VideoConfig c;
    c.width = static_cast<int>(v->NumberAt("width").value_or(c.width));
    c.height = static_cast<int>(v->NumberAt("height").value_or(c.height));
    c.fps = v->NumberAt("fps").value_or(c.fps);
    c.playback_speed = v->NumberAt("playback_speed").value_or(c.playback_speed);
    c.camera = v->StringAt("camera").value_or(c.camera);
    c.trails = v->BoolAt("trails").value_or(c.trails);
    c.radii = v->BoolAt("radii").value_or(c.radii);
    c.overlay = v->BoolAt("overlay").value_or(c.overlay);
    c.trail_length_s = v->NumberAt("trail_length_s").value_or(c.trail_length_s);
    c.preset = v->StringAt("preset").value_or(c.preset);
    c.crf = static_cast<int>(v->NumberAt("crf").value_or(c.crf));
    info.video = c;
  }
  return info;
}

}  // namespace

RunInfo LoadRunInfo(const std::string& path) { return FromJson(LoadJsonFile(path), path); }

RunInfo ParseRunInfo(const std::string& json_text, const std::string& source) {
  return FromJson(ParseJson(json_text, source), source);
}

}  // namespace tacsim
