// Non-throwing filesystem queries for paths that come from user input (scenario keys, command
// line). std::filesystem's throwing overloads raise filesystem_error for, e.g., a name longer than
// the OS allows; a user's bad path must become an InputError (exit 2), never an internal error.
#pragma once

#include <filesystem>
#include <string>

namespace tacsim {

// True when `p` names an existing file or directory; false on any error (missing, too long,
// permission denied, ...).
bool PathExists(const std::filesystem::path& p) noexcept;

// True when `p` names an existing directory; false on any error.
bool IsDirectory(const std::filesystem::path& p) noexcept;

// Empty when `p` exists; otherwise why it cannot be used: "not found", or the OS's reason
// ("File name too long", "Permission denied", ...).
std::string MissingReason(const std::filesystem::path& p);

// Where tacsim's shipped data (models/, scenes/ with scenes/worlds/ and the thesis scenes) is:
//   1. the environment variable TACSIM_DATA_DIR, when set and not empty;
//   2. else PREFIX/share/tacsim, for a binary in PREFIX/bin (an install, `cmake --install`),
//      found from the running executable's own path (/proc/self/exe), when it holds models/;
//   3. else the source tree the binary was built from (a build tree).
// Relative paths in a scenario that are not found next to the scenario file are looked up here.
std::string DataDir();

}  // namespace tacsim
