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

}  // namespace tacsim
