// Every test program fails a test on any MuJoCo warning (as MuJoCo's own tests do: its
// test/fixture.h installs mju_user_warning): mujoco_warnings.cc installs a handler before main
// that turns a warning into a test failure naming it. A test that provokes a warning on purpose
// declares it for a scope:
//
//   testing::ExpectMujocoWarnings expect("Nan, Inf or huge value in QACC");  // at least once
//   ... run ...
//
// Inside the scope a warning containing the text is counted instead of failing, any other still
// fails, and at the end of the scope fewer than `at_least` matching warnings is a failure too.
// The runner keeps a handler an application installed (src/sim/simulation.cc), so the one here
// stays in force.
#ifndef TACSIM_TESTS_HARNESS_MUJOCO_WARNINGS_H_
#define TACSIM_TESTS_HARNESS_MUJOCO_WARNINGS_H_

#include <string>

namespace tacsim::testing {

class ExpectMujocoWarnings {
 public:
  explicit ExpectMujocoWarnings(std::string text, int at_least = 1);
  ~ExpectMujocoWarnings();
  ExpectMujocoWarnings(const ExpectMujocoWarnings&) = delete;
  ExpectMujocoWarnings& operator=(const ExpectMujocoWarnings&) = delete;
  int seen() const;

 private:
  std::string text_;
  int at_least_;
};

}  // namespace tacsim::testing

#endif  // TACSIM_TESTS_HARNESS_MUJOCO_WARNINGS_H_
