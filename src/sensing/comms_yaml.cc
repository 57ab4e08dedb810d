// The reader of the scenario's `comms:` section (declared in comms.h beside CommsConfig).
#include "src/sensing/comms.h"

#include "src/yaml/yaml_reader.h"

namespace tacsim {

void ReadCommsConfig(YamlMap& m, CommsConfig* c) {
  c->radius_m = m.Number("radius_m", c->radius_m, Range::Positive());
  c->latency_s = m.Number("latency_s", c->latency_s, Range::Closed(0, 10));
  c->loss_prob = m.Number("loss_prob", c->loss_prob, {0.0, 1.0, false, true});
  m.Finish();
}

}  // namespace tacsim
