// Error types shared by every module. Bad user input (a malformed file, an unknown key, a value
// out of range) is an InputError; the CLI maps it to exit code 2. Everything else that throws is
// an internal error (exit 1).
#ifndef TACSIM_SRC_COMMON_ERROR_H_
#define TACSIM_SRC_COMMON_ERROR_H_

#include <stdexcept>
#include <string>
#include <utility>

namespace tacsim {

// Where a piece of bad input is. Every field may be empty (0 for the numbers).
struct InputLocation {
  InputLocation() = default;
  InputLocation(std::string file_name, int line_number = 0, int column_number = 0,
                std::string key = "", std::string override_text = "")
      : file(std::move(file_name)), line(line_number), column(column_number),
        key_path(std::move(key)), override_assignment(std::move(override_text)) {}

  std::string file;      // the input file ("" when the error is about no file, e.g. a flag)
  int line = 0;          // 1-based line in `file` (0: not known)
  int column = 0;        // 1-based column (0: not known; only YAML syntax errors have one)
  std::string key_path;  // "vehicles.0.tactic.type" ("": the file as a whole)
  // The --set assignment ("a.b=1") that gave the value, when it came from one: it stands for the
  // line, which would be that of the override's own one-line text.
  std::string override_assignment;

  bool empty() const { return file.empty() && key_path.empty(); }
  // "file:line:column: key 'a.b'", "file (--set a.b=1): key 'a.b'", "file", ... (parts that are
  // not known are left out).
  std::string ToString() const;
};

// Bad user input. The CLI maps it to exit code 2. what() is "<location>: <message>" (just the
// message when the location is empty); the parts are kept as data for callers and tests.
class InputError : public std::runtime_error {
 public:
  // An error about no particular file or key: what() is `message`.
  explicit InputError(const std::string& message) : InputError(InputLocation{}, message) {}
  InputError(InputLocation where, std::string message);

  const InputLocation& where() const { return where_; }
  const std::string& file() const { return where_.file; }
  int line() const { return where_.line; }
  const std::string& key_path() const { return where_.key_path; }
  const std::string& message() const { return message_; }

  // This error as seen from `outer`, the input that referred to what the error is about (a
  // scenario key naming a model file): located at `outer`, with this error's what() as message.
  // An empty `outer` returns this error unchanged.
  InputError Within(const InputLocation& outer) const;
  // The same message at another location.
  InputError At(InputLocation where) const { return InputError(std::move(where), message_); }

 private:
  InputLocation where_;
  std::string message_;
};

}  // namespace tacsim

#endif  // TACSIM_SRC_COMMON_ERROR_H_
