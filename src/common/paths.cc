#include "src/common/paths.h"

#include <cstdlib>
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

std::string DataDir() {
  if (const char* env = std::getenv("TACSIM_DATA_DIR"); env && *env) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path share = exe.parent_path().parent_path() / "share" / "tacsim";
    if (IsDirectory(share / "models")) return share.string();
  }
  return TACSIM_SOURCE_DIR;
}

}  // namespace tacsim
