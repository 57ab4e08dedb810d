// The reader of a scenario's `imu:` section (declared in imu.h beside ImuConfig).
#include "src/estimation/imu.h"

#include "src/yaml/yaml_reader.h"

namespace tacsim {

void ReadImuConfig(YamlMap& m, ImuConfig* c) {
  c->ideal = m.Bool("ideal", c->ideal);
  c->accel_noise_density = m.Number("accel_noise_density", c->accel_noise_density, Range::Closed(0, 1));
  c->accel_bias_random_walk = m.Number("accel_bias_random_walk", c->accel_bias_random_walk, Range::Closed(0, 1));
  c->accel_bias_init_mps2 = m.Number("accel_bias_init_mps2", c->accel_bias_init_mps2, Range::Closed(0, 2));
  c->gyro_noise_density = m.Number("gyro_noise_density", c->gyro_noise_density, Range::Closed(0, 0.1));
  c->gyro_bias_random_walk = m.Number("gyro_bias_random_walk", c->gyro_bias_random_walk, Range::Closed(0, 0.1));
  c->gyro_bias_init_radps = m.Number("gyro_bias_init_radps", c->gyro_bias_init_radps, Range::Closed(0, 0.5));
  m.Finish();
}

}  // namespace tacsim
