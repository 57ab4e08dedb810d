#include "src/common/error.h"

#include <utility>

namespace tacsim {

std::string InputLocation::ToString() const {
  // Appends only: GCC 12 warns (-Wrestrict, a false positive) on `":" + std::to_string(n)` here.
  std::string s = file;
  if (!override_assignment.empty()) {
    s += " (--set ";
    s += override_assignment;
    s += ')';
  } else if (line > 0) {
    s += ':';
    s += std::to_string(line);
    if (column > 0) {
      s += ':';
      s += std::to_string(column);
    }
  }
  if (!key_path.empty()) {
    if (!s.empty()) s += ": ";
    s += "key '";
    s += key_path;
    s += '\'';
  }
  return s;
}

namespace {

std::string Compose(const InputLocation& where, const std::string& message) {
  const std::string at = where.ToString();
  return at.empty() ? message : at + ": " + message;
}

}  // namespace

InputError::InputError(InputLocation where, std::string message)
    : std::runtime_error(Compose(where, message)), where_(std::move(where)), message_(std::move(message)) {}

InputError InputError::Within(const InputLocation& outer) const {
  if (outer.empty()) return *this;
  return InputError(outer, what());
}

}  // namespace tacsim
