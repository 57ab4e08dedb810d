// Strict, self-describing reading of YAML input (scenarios, tactic parameters, model files).
//
// Every read names the key; every error names file, line and key path, and says what was
// expected. Keys that are present but never read are errors too (with the closest valid key
// suggested), so a misspelt key never silently falls back to a default.
#ifndef TACSIM_SRC_YAML_YAML_READER_H_
#define TACSIM_SRC_YAML_YAML_READER_H_

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "src/common/error.h"

namespace tacsim {

// An inclusive or exclusive numeric range for validation.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool max_exclusive = false;
  static Range Positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range NonNegative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static Range Closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range Any() { return {}; }
  bool Contains(double v) const;
  std::string Describe() const;
};

// One key a YamlMap was asked for: the schema of a reader, discovered by running it (see
// KeyRecorder). Leaves are numbers, integers, booleans, strings and number lists; sections are
// maps and lists of maps.
struct KeyRecord {
  enum class Kind { kNumber, kInteger, kBool, kString, kNumbers, kSection, kSectionList };
  std::string file;                  // the file it was read from
  std::string path;                  // full key path, lists by index: "vehicles.0.tactic.params.radius_m"
  Kind kind = Kind::kNumber;
  bool required = false;             // no default: the key must be given
  std::string default_text;          // the default as YAML text ("" when required)
  Range range;                       // numbers, integers and number lists
  std::vector<std::string> allowed;  // strings: the valid values (empty: any)
  size_t min_size = 0, max_size = 0; // number lists: the valid lengths
  bool given = false;                // present in the input
  std::string value_text;            // the value read (the default when absent), as YAML text
  // "m", "s", "m/s", "rad/s", "Hz", ... from the key's suffix (_m, _s, _mps, _radps, _hz, ...);
  // "" when the name carries no unit.
  std::string Unit() const;
  std::string KindName() const;
};

// While one exists, every YamlMap read on this thread appends a KeyRecord: running a reader (a
// scenario parse, a tactic factory) under a recorder yields the keys it accepts, with defaults
// and ranges, so documentation and tests follow the code instead of a hand-kept list.
class KeyRecorder {
 public:
  KeyRecorder();
  ~KeyRecorder();
  KeyRecorder(const KeyRecorder&) = delete;
  KeyRecorder& operator=(const KeyRecorder&) = delete;
  const std::vector<KeyRecord>& records() const { return records_; }
  // The last record of `path`, or nullptr.
  const KeyRecord* Find(const std::string& path) const;
  // The recorder of this thread, or nullptr.
  static KeyRecorder* Active();
  void Add(KeyRecord r) { records_.push_back(std::move(r)); }

 private:
  std::vector<KeyRecord> records_;
  KeyRecorder* previous_;
};

// Levenshtein distance, for "did you mean" suggestions.
int EditDistance(const std::string& a, const std::string& b);
// The closest candidate to `key` (empty if none is reasonably close).
std::string ClosestKey(const std::string& key, const std::vector<std::string>& candidates);

// A strict view of a YAML mapping. Reads record which keys were used; Finish() rejects the rest.
class YamlMap {
 public:
  // `file` names the source for messages; `path` is the key path of this map ("" at the root).
  YamlMap(YAML::Node node, std::string file, std::string path);
  // An empty map (for optional sections that are absent).
  static YamlMap Empty(std::string file, std::string path);

  bool Has(const std::string& key) const;
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  const YAML::Node& node() const { return node_; }

  // Scalars. A default of std::nullopt makes the key required.
  double Number(const std::string& key, std::optional<double> def, Range range = Range::Any());
  int Integer(const std::string& key, std::optional<int> def, Range range = Range::Any());
  bool Bool(const std::string& key, std::optional<bool> def);
  std::string String(const std::string& key, std::optional<std::string> def,
                     const std::vector<std::string>& allowed = {});
  // Fixed-size and free-size number lists.
  Eigen::Vector3d Vec3(const std::string& key, std::optional<Eigen::Vector3d> def,
                       Range range = Range::Any());
  Eigen::Vector2d Vec2(const std::string& key, std::optional<Eigen::Vector2d> def,
                       Range range = Range::Any());
  std::vector<double> Numbers(const std::string& key, std::optional<std::vector<double>> def,
                              Range range = Range::Any(), size_t min_size = 0,
                              size_t max_size = std::numeric_limits<size_t>::max());

  // Nested maps. Map() requires the key; OptionalMap() returns an empty map if absent.
  YamlMap Map(const std::string& key);
  YamlMap OptionalMap(const std::string& key);
  // A list of maps (required unless allow_missing; then absent means empty).
  std::vector<YamlMap> MapList(const std::string& key, bool allow_missing = false);
  // Marks a key as consumed without reading it (for keys handled elsewhere).
  void Skip(const std::string& key);

  // Throws InputError for every key that was present but never read.
  void Finish() const;

  // InputError at Location(key): "file:line: key 'a.b.c': message".
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;
  // Fail() for a missing required key, suggesting the closest unread key of this map.
  [[noreturn]] void FailMissing(const std::string& key, const std::string& message) const;
  // Where `key` is: this file, the key's line if present (else this map's) and its key path.
  InputLocation Location(const std::string& key) const;
  std::string KeyPath(const std::string& key) const;

 private:
  YAML::Node Get(const std::string& key);
  // Appends a KeyRecord for `key` to the active KeyRecorder, if any.
  void Record(const std::string& key, KeyRecord::Kind kind, bool required, std::string default_text,
              std::string value_text, Range range = Range::Any(),
              const std::vector<std::string>& allowed = {}, size_t min_size = 0, size_t max_size = 0) const;
  double ToNumber(const YAML::Node& n, const std::string& key, Range range) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::shared_ptr<std::set<std::string>> used_;
};

// Loads a YAML file as a mapping; errors (missing file, syntax, duplicate keys, alias bombs)
// become InputError with line.
YAML::Node LoadYamlFile(const std::string& path);
// The same for YAML text; `name` stands for the file in messages.
YAML::Node LoadYamlString(const std::string& text, const std::string& name);

// Applies one `key.path=value` override (lists indexed by number: vehicles.0.tactic.type).
// The value is parsed as YAML, so numbers, booleans, [lists] and {maps} all work. The path must
// name an existing key or a new key of an existing map.
void ApplyOverride(YAML::Node root, const std::string& assignment);

}  // namespace tacsim

#endif  // TACSIM_SRC_YAML_YAML_READER_H_
