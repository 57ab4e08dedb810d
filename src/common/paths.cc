#include "src/common/paths.h"

#include <system_error>

namespace tacsim {
namespace fs = std::filesystem;

bool PathExists(const fs::path& p) noexcept {
  std::error_code ec;
  return fs::exists(p, ec) && !ec;
}

bool IsDirectory(const fs::path& p) noexcept {
  std::error_code ec;
  return fs::is_directory(p, ec) && !ec;
}

std::string MissingReason(const fs::path& p) {
  std::error_code ec;
  if (fs::exists(p, ec) && !ec) return "";
  if (!ec || ec == std::errc::no_such_file_or_directory) return "not found";
  return ec.message();
}

}  // namespace tacsim
