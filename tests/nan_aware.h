// Worst-of accumulations that keep a NaN: std::max(acc, NaN) and std::min(acc, NaN) return acc,
// so a NaN sample would vanish and a bound on the result pass. These return NaN once any operand
// is NaN, and every EXPECT_LT / EXPECT_GT on the result then fails.
#ifndef TACSIM_TESTS_NAN_AWARE_H_
#define TACSIM_TESTS_NAN_AWARE_H_

#include <algorithm>
#include <cmath>
#include <limits>

namespace tacsim::testing {

inline double MaxOrNaN(double a, double b) {
  return std::isnan(a) || std::isnan(b) ? std::numeric_limits<double>::quiet_NaN() : std::max(a, b);
}
inline double MinOrNaN(double a, double b) {
  return std::isnan(a) || std::isnan(b) ? std::numeric_limits<double>::quiet_NaN() : std::min(a, b);
}

}  // namespace tacsim::testing

#endif  // TACSIM_TESTS_NAN_AWARE_H_
