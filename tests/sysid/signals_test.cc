#include "src/sysid/signals.h"

#include <gtest/gtest.h>

#include <cmath>

#include "src/yaml/yaml_reader.h"

namespace tacsim::sysid {
namespace {

TEST(SignalsTest, StepSequenceLevelsAndTimes) {
  StepSpec spec;
  spec.amplitude = 0.8;
  spec.hold_s = 10.0;
  spec.count = 5;
  spec.lead_in_s = 4.0;
  spec.offset = 1.0;
  const PiecewiseConstant s = StepSequence(spec);
  EXPECT_DOUBLE_EQ(s.Duration(), 4.0 + 5 * 10.0);
  EXPECT_DOUBLE_EQ(s.At(0.0), 1.0);
  EXPECT_DOUBLE_EQ(s.At(3.99), 1.0);
  EXPECT_DOUBLE_EQ(s.At(4.0), 1.8);   // + amplitude
  EXPECT_DOUBLE_EQ(s.At(14.5), 1.0);  // back to the offset
  EXPECT_DOUBLE_EQ(s.At(24.5), 0.2);  // - amplitude
  EXPECT_DOUBLE_EQ(s.At(34.5), 1.0);
  EXPECT_DOUBLE_EQ(s.At(44.5), 1.8);  // pattern repeats
  EXPECT_DOUBLE_EQ(s.At(100.0), 1.8);  // holds the last level
  const std::vector<double> samples = s.Sample(0.5);
  ASSERT_EQ(samples.size(), 108u);
  EXPECT_DOUBLE_EQ(samples[7], 1.0);  // t = 3.5
  EXPECT_DOUBLE_EQ(samples[8], 1.8);  // t = 4.0: the new level is held from its start time
  EXPECT_THROW(StepSequence(StepSpec{0.0, 1.0, 1, 0.0, 0.0}), InputError);
  EXPECT_THROW(StepSequence(StepSpec{1.0, -1.0, 1, 0.0, 0.0}), InputError);
}

TEST(SignalsTest, PrbsIsSeededBinaryAndSwitchesOnTheClock) {
  PrbsSpec spec;
  spec.amplitude = 0.5;
  spec.bit_s = 2.0;
  spec.bits = 400;
  spec.lead_in_s = 3.0;
  spec.seed = 9;
  const PiecewiseConstant p = Prbs(spec);
  EXPECT_DOUBLE_EQ(p.Duration(), 3.0 + 400 * 2.0);
  EXPECT_DOUBLE_EQ(p.At(1.0), 0.0);
  // Every segment after the lead-in starts on the clock and alternates sign.
  int switches = 0;
  double high_time = 0.0;
  for (size_t i = 1; i < p.levels().size(); ++i) {
    const double k = (p.times()[i] - 3.0) / 2.0;
    EXPECT_NEAR(k, std::round(k), 1e-12);
    EXPECT_EQ(std::abs(p.levels()[i]), 0.5);
    if (i > 1) {
      EXPECT_EQ(p.levels()[i], -p.levels()[i - 1]);
      ++switches;
    }
    if (p.levels()[i] > 0) high_time += p.times()[i + 1] - p.times()[i];
  }
  // Fair independent bits: ~half the time high, a switch at ~half the clock edges (binomial
  // standard deviations: 0.025 and 10 switches; bounds at ~4 sigma).
  EXPECT_NEAR(high_time / 800.0, 0.5, 0.1);
  EXPECT_NEAR(switches, 200, 40);
  // Same seed, same signal; another seed differs.
  const PiecewiseConstant again = Prbs(spec);
  EXPECT_EQ(again.times(), p.times());
  EXPECT_EQ(again.levels(), p.levels());
  spec.seed = 10;
  EXPECT_NE(Prbs(spec).times(), p.times());
}

}  // namespace
}  // namespace tacsim::sysid
