// The reader of a scenario's `mocap:` section (declared in mocap.h beside MocapConfig).
#include "src/sensing/mocap.h"

#include "src/yaml/yaml_reader.h"

namespace tacsim {

void ReadMocapConfig(YamlMap& m, MocapConfig* c) {
  c->rate_hz = m.Number("rate_hz", c->rate_hz, Range::Positive());
  c->position_noise_m = m.Number("position_noise_m", c->position_noise_m, Range::Closed(0, 1));
  c->attitude_noise_rad = m.Number("attitude_noise_rad", c->attitude_noise_rad, Range::Closed(0, 0.5));
  c->gyro_noise_radps = m.Number("gyro_noise_radps", c->gyro_noise_radps, Range::Closed(0, 5));
  c->latency_s = m.Number("latency_s", c->latency_s, Range::Closed(0, 1));
  c->velocity_cutoff_hz = m.Number("velocity_cutoff_hz", c->velocity_cutoff_hz, Range::Positive());
  // Gilbert's burst model needs a / (a + 1/L) = p with a <= 1: p <= L / (L + 1), so p <= 0.5 always works.
  c->dropout_prob = m.Number("dropout_prob", c->dropout_prob, Range::Closed(0, 0.5));
  c->dropout_burst_frames = m.Number("dropout_burst_frames", c->dropout_burst_frames, Range::Closed(1, 1000));
  m.Finish();
}

}  // namespace tacsim
