#include "tests/harness/mujoco_warnings.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <mutex>

namespace tacsim::testing {
namespace {

std::mutex mu;
const std::string* expected = nullptr;  // under mu
int matched = 0;                        // under mu

void FailOnWarning(const char* msg) {
  {
    std::lock_guard<std::mutex> lock(mu);
    if (expected != nullptr && std::string(msg).find(*expected) != std::string::npos) {
      ++matched;
      return;
    }
  }
  ADD_FAILURE() << "MuJoCo warning: " << msg;
}

// Installed before main, so before any test builds a model.
const bool installed = [] {
  mju_user_warning = FailOnWarning;
  return true;
}();

}  // namespace

ExpectMujocoWarnings::ExpectMujocoWarnings(std::string text, int at_least) : text_(std::move(text)), at_least_(at_least) {
  std::lock_guard<std::mutex> lock(mu);
  expected = &text_;
  matched = 0;
}

ExpectMujocoWarnings::~ExpectMujocoWarnings() {
  int n;
  {
    std::lock_guard<std::mutex> lock(mu);
    expected = nullptr;
    n = matched;
  }
  EXPECT_GE(n, at_least_) << "expected MuJoCo warning '" << text_ << "' " << at_least_ << "+ times, saw " << n;
}

int ExpectMujocoWarnings::seen() const {
  std::lock_guard<std::mutex> lock(mu);
  return matched;
}

}  // namespace tacsim::testing
