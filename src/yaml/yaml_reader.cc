#include "src/yaml/yaml_reader.h"

#include "src/common/paths.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace tacsim {

bool Range::Contains(double v) const {
  if (min_exclusive ? !(v > min) : !(v >= min)) return false;
  if (max_exclusive ? !(v < max) : !(v <= max)) return false;
  return true;
}

std::string Range::Describe() const {
  std::ostringstream s;
  const bool has_min = std::isfinite(min), has_max = std::isfinite(max);
  if (has_min && has_max) {
    s << "in " << (min_exclusive ? "(" : "[") << min << ", " << max << (max_exclusive ? ")" : "]");
  } else if (has_min) {
    s << (min_exclusive ? "> " : ">= ") << min;
  } else if (has_max) {
    s << (max_exclusive ? "< " : "<= ") << max;
  } else {
    s << "finite";
  }
  return s.str();
}

std::string KeyRecord::Unit() const {
  const std::string name = path.substr(path.rfind('.') == std::string::npos ? 0 : path.rfind('.') + 1);
  // Longest suffix first (_mps2 before _mps before _s).
  static const std::vector<std::pair<std::string, std::string>> kUnits = {
      {"_mps2", "m/s^2"}, {"_radps", "rad/s"}, {"_per_s", "1/s"}, {"_mps", "m/s"}, {"_rad", "rad"},
      {"_pct", "%"},      {"_hz", "Hz"},       {"_nm", "N m"},    {"_n", "N"},     {"_kg", "kg"},
      {"_us", "us"},      {"_m", "m"},         {"_s", "s"}};
  for (const auto& [suffix, unit] : kUnits) {
    if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      return unit;
    }
  }
  return "";
}

std::string KeyRecord::KindName() const {
  switch (kind) {
    case Kind::kNumber: return "number";
    case Kind::kInteger: return "integer";
    case Kind::kBool: return "bool";
    case Kind::kString: return "string";
    case Kind::kNumbers: return "numbers";
    case Kind::kSection: return "section";
    case Kind::kSectionList: return "list";
  }
  return "?";
}

namespace {
thread_local KeyRecorder* g_recorder = nullptr;

// The shortest text that reads back as `v` (0.6, not 0.59999999999999998).
std::string NumberText(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

std::string NumbersText(const std::vector<double>& v) {
  std::string t = "[";
  for (size_t i = 0; i < v.size(); ++i) t += (i ? ", " : "") + NumberText(v[i]);
  return t + "]";
}
}  // namespace

KeyRecorder::KeyRecorder() : previous_(g_recorder) { g_recorder = this; }
KeyRecorder::~KeyRecorder() { g_recorder = previous_; }
KeyRecorder* KeyRecorder::Active() { return g_recorder; }

const KeyRecord* KeyRecorder::Find(const std::string& path) const {
  for (auto it = records_.rbegin(); it != records_.rend(); ++it) {
    if (it->path == path) return &*it;
  }
  return nullptr;
}

void YamlMap::Record(const std::string& key, KeyRecord::Kind kind, bool required, std::string default_text,
                     std::string value_text, Range range, const std::vector<std::string>& allowed,
                     size_t min_size, size_t max_size) const {
  KeyRecorder* r = KeyRecorder::Active();
  if (!r) return;
  KeyRecord k;
  k.file = file_;
  k.path = KeyPath(key);
  k.kind = kind;
  k.required = required;
  k.default_text = std::move(default_text);
  k.value_text = std::move(value_text);
  k.range = range;
  k.allowed = allowed;
  k.min_size = min_size;
  k.max_size = max_size;
  k.given = Has(key);
  r->Add(std::move(k));
}

int EditDistance(const std::string& a, const std::string& b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      const int sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string ClosestKey(const std::string& key, const std::vector<std::string>& candidates) {
  std::string best;
  int best_d = std::numeric_limits<int>::max();
  for (const auto& c : candidates) {
    const int d = EditDistance(key, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  // Accept suggestions within about a third of the key length (at least 2 edits).
  const int limit = std::max<int>(2, static_cast<int>(key.size()) / 3);
  return best_d <= limit ? best : std::string();
}

YamlMap::YamlMap(YAML::Node node, std::string file, std::string path)
    : node_(node), file_(std::move(file)), path_(std::move(path)),
      used_(std::make_shared<std::set<std::string>>()) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) {
    throw InputError({file_, node_.Mark().line + 1, 0, path_.empty() ? "<root>" : path_},
                     "expected a mapping of key: value");
  }
}

YamlMap YamlMap::Empty(std::string file, std::string path) {
  return YamlMap(YAML::Node(YAML::NodeType::Map), std::move(file), std::move(path));
}

bool YamlMap::Has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

std::string YamlMap::KeyPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

InputLocation YamlMap::Location(const std::string& key) const {
  YAML::Mark mark = node_.Mark();
  if (node_.IsMap() && node_[key].IsDefined()) mark = node_[key].Mark();
  return {file_, mark.line + 1, 0, KeyPath(key)};  // yaml-cpp's lines count from 0, -1: none
}

void YamlMap::Fail(const std::string& key, const std::string& message) const {
  throw InputError(Location(key), message);
}

void YamlMap::FailMissing(const std::string& key, const std::string& message) const {
  // A required key is often missing because it is misspelt: name the closest unread key.
  std::vector<std::string> unread;
  if (node_.IsMap()) {
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      if (it->first.IsScalar() && !used_->count(it->first.Scalar())) unread.push_back(it->first.Scalar());
    }
  }
  const std::string near = ClosestKey(key, unread);
  if (near.empty()) Fail(key, message);
  std::ostringstream s;
  s << message << " (found '" << near << "'";
  if (node_[near].Mark().line >= 0) s << " on line " << node_[near].Mark().line + 1;
  s << ": misspelt?)";
  Fail(key, s.str());
}

YAML::Node YamlMap::Get(const std::string& key) {
  used_->insert(key);
  if (!node_.IsMap()) return YAML::Node();
  YAML::Node n = node_[key];
  return n;
}

void YamlMap::Skip(const std::string& key) { used_->insert(key); }

double YamlMap::ToNumber(const YAML::Node& n, const std::string& key, Range range) const {
  if (!n.IsScalar()) Fail(key, "expected a number");
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    Fail(key, "expected a number, got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(v)) Fail(key, "must be finite, got '" + n.Scalar() + "'");
  if (!range.Contains(v)) {
    std::ostringstream s;
    s << "must be " << range.Describe() << ", got " << n.Scalar();
    Fail(key, s.str());
  }
  return v;
}

double YamlMap::Number(const std::string& key, std::optional<double> def, Range range) {
  YAML::Node n = Get(key);
  double v = 0.0;
  if (!n.IsDefined() || n.IsNull()) {
    if (!def) FailMissing(key, "required number is missing");
    v = *def;
  } else {
    v = ToNumber(n, key, range);
  }
  Record(key, KeyRecord::Kind::kNumber, !def, def ? NumberText(*def) : "", NumberText(v), range);
  return v;
}

int YamlMap::Integer(const std::string& key, std::optional<int> def, Range range) {
  YAML::Node n = Get(key);
  if (!n.IsDefined() || n.IsNull()) {
    if (!def) FailMissing(key, "required integer is missing");
    Record(key, KeyRecord::Kind::kInteger, false, std::to_string(*def), std::to_string(*def), range);
    return *def;
  }
  const double v = ToNumber(n, key, range);
  if (v != std::floor(v) || std::fabs(v) > 2e9) Fail(key, "expected an integer, got " + n.Scalar());
  const int i = static_cast<int>(v);
  Record(key, KeyRecord::Kind::kInteger, !def, def ? std::to_string(*def) : "", std::to_string(i), range);
  return i;
}

bool YamlMap::Bool(const std::string& key, std::optional<bool> def) {
  YAML::Node n = Get(key);
  if (!n.IsDefined() || n.IsNull()) {
    if (!def) FailMissing(key, "required boolean is missing");
    Record(key, KeyRecord::Kind::kBool, false, *def ? "true" : "false", *def ? "true" : "false");
    return *def;
  }
  if (!n.IsScalar()) Fail(key, "expected true or false");
  bool b = false;
  try {
    b = n.as<bool>();
  } catch (const YAML::Exception&) {
    Fail(key, "expected true or false, got '" + n.Scalar() + "'");
  }
  Record(key, KeyRecord::Kind::kBool, !def, def ? (*def ? "true" : "false") : "", b ? "true" : "false");
  return b;
}

std::string YamlMap::String(const std::string& key, std::optional<std::string> def,
                            const std::vector<std::string>& allowed) {
  YAML::Node n = Get(key);
  std::string v;
  if (!n.IsDefined() || n.IsNull()) {
    if (!def) FailMissing(key, "required string is missing");
    v = *def;
  } else {
    if (!n.IsScalar()) Fail(key, "expected a string");
    v = n.Scalar();
  }
  if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
    std::ostringstream s;
    s << "unknown value '" << v << "'";
    const std::string near = ClosestKey(v, allowed);
    if (!near.empty()) s << " (did you mean '" << near << "'?)";
    s << "; valid: ";
    for (size_t i = 0; i < allowed.size(); ++i) s << (i ? ", " : "") << allowed[i];
    Fail(key, s.str());
  }
  Record(key, KeyRecord::Kind::kString, !def, def.value_or(""), v, Range::Any(), allowed);
  return v;
}

std::vector<double> YamlMap::Numbers(const std::string& key, std::optional<std::vector<double>> def,
                                     Range range, size_t min_size, size_t max_size) {
  YAML::Node n = Get(key);
  if (!n.IsDefined() || n.IsNull()) {
    if (!def) FailMissing(key, "required list of numbers is missing");
    Record(key, KeyRecord::Kind::kNumbers, false, NumbersText(*def), NumbersText(*def), range, {}, min_size,
           max_size);
    return *def;
  }
  if (!n.IsSequence()) Fail(key, "expected a list of numbers like [1, 2, 3]");
  std::vector<double> out;
  for (size_t i = 0; i < n.size(); ++i) out.push_back(ToNumber(n[i], key, range));
  if (out.size() < min_size || out.size() > max_size) {
    std::ostringstream s;
    if (min_size == max_size) {
      s << "expected exactly " << min_size << " numbers, got " << out.size();
    } else {
      s << "expected between " << min_size << " and " << max_size << " numbers, got " << out.size();
    }
    Fail(key, s.str());
  }
  Record(key, KeyRecord::Kind::kNumbers, !def, def ? NumbersText(*def) : "", NumbersText(out), range, {},
         min_size, max_size);
  return out;
}

Eigen::Vector3d YamlMap::Vec3(const std::string& key, std::optional<Eigen::Vector3d> def,
                              Range range) {
  std::optional<std::vector<double>> d;
  if (def) d = std::vector<double>{(*def)[0], (*def)[1], (*def)[2]};
  const auto v = Numbers(key, d, range, 3, 3);
  return {v[0], v[1], v[2]};
}

Eigen::Vector2d YamlMap::Vec2(const std::string& key, std::optional<Eigen::Vector2d> def,
                              Range range) {
  std::optional<std::vector<double>> d;
  if (def) d = std::vector<double>{(*def)[0], (*def)[1]};
  const auto v = Numbers(key, d, range, 2, 2);
  return {v[0], v[1]};
}

YamlMap YamlMap::Map(const std::string& key) {
  YAML::Node n = Get(key);
  if (!n.IsDefined() || n.IsNull()) FailMissing(key, "required section is missing");
  if (!n.IsMap()) Fail(key, "expected a mapping of key: value");
  Record(key, KeyRecord::Kind::kSection, true, "", "");
  return YamlMap(n, file_, KeyPath(key));
}

YamlMap YamlMap::OptionalMap(const std::string& key) {
  YAML::Node n = Get(key);
  if (!n.IsDefined() || n.IsNull()) {
    Record(key, KeyRecord::Kind::kSection, false, "{}", "{}");
    return Empty(file_, KeyPath(key));
  }
  if (!n.IsMap()) Fail(key, "expected a mapping of key: value");
  Record(key, KeyRecord::Kind::kSection, false, "{}", "");
  return YamlMap(n, file_, KeyPath(key));
}

std::vector<YamlMap> YamlMap::MapList(const std::string& key, bool allow_missing) {
  YAML::Node n = Get(key);
  std::vector<YamlMap> out;
  if (!n.IsDefined() || n.IsNull()) {
    if (!allow_missing) FailMissing(key, "required list is missing");
    Record(key, KeyRecord::Kind::kSectionList, false, "[]", "[]");
    return out;
  }
  if (!n.IsSequence()) Fail(key, "expected a list (entries starting with '- ')");
  Record(key, KeyRecord::Kind::kSectionList, !allow_missing, allow_missing ? "[]" : "", "");
  for (size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsMap()) {
      throw InputError({file_, n[i].Mark().line + 1, 0, KeyPath(key) + "." + std::to_string(i)},
                       "expected a mapping of key: value");
    }
    out.emplace_back(n[i], file_, KeyPath(key) + "." + std::to_string(i));
  }
  return out;
}

void YamlMap::Finish() const {
  if (!node_.IsMap()) return;
  std::vector<std::string> valid(used_->begin(), used_->end());
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (used_->count(k)) continue;
    std::ostringstream s;
    s << "unknown key";
    const std::string near = ClosestKey(k, valid);
    if (!near.empty()) s << " (did you mean '" << near << "'?)";
    if (!valid.empty()) {
      s << "; valid here: ";
      for (size_t i = 0; i < valid.size(); ++i) s << (i ? ", " : "") << valid[i];
    }
    throw InputError({file_, it->first.Mark().line + 1, 0, KeyPath(k)}, s.str());
  }
}

namespace {

// Limits of CheckYamlTree: aliases can make a small file expand into a huge (or, with a
// self-referencing anchor, endless) tree, so the walk is bounded.
constexpr int kMaxYamlDepth = 64;
constexpr long kMaxYamlNodes = 1000000;

// Rejects duplicate keys (yaml-cpp keeps one silently; YAML 1.2 section 3.2.1.1 requires map keys
// to be unique), non-scalar keys, excessive nesting and alias bombs.
void CheckYamlTree(const YAML::Node& n, const std::string& file, const std::string& path, int depth,
                   long* budget) {
  auto at = [&](const YAML::Node& node, const std::string& key_path) {
    return InputLocation{file, node.Mark().line + 1, 0, key_path};
  };
  if (--*budget < 0) throw InputError({file}, "too many YAML nodes (recursive or exploding aliases?)");
  if (depth > kMaxYamlDepth) {
    throw InputError(at(n, path), "nested deeper than " + std::to_string(kMaxYamlDepth) +
                                      " levels (recursive alias?)");
  }
  if (n.IsMap()) {
    std::set<std::string> seen;
    for (auto it = n.begin(); it != n.end(); ++it) {
      if (!it->first.IsScalar()) throw InputError(at(it->first, path), "keys must be plain names");
      const std::string k = it->first.Scalar();
      const std::string kp = path.empty() ? k : path + "." + k;
      if (!seen.insert(k).second) throw InputError(at(it->first, kp), "duplicate key");
      CheckYamlTree(it->second, file, kp, depth + 1, budget);
    }
  } else if (n.IsSequence()) {
    for (size_t i = 0; i < n.size(); ++i) {
      CheckYamlTree(n[i], file, path + "." + std::to_string(i), depth + 1, budget);
    }
  }
}

}  // namespace

YAML::Node LoadYamlString(const std::string& text, const std::string& name) {
  try {
    YAML::Node n = YAML::Load(text);
    if (!n.IsMap()) throw InputError({name, 1}, "expected a YAML mapping at the top level");
    long budget = kMaxYamlNodes;
    CheckYamlTree(n, name, "", 0, &budget);
    return n;
  } catch (const YAML::Exception& e) {
    throw InputError({name, e.mark.line + 1, e.mark.column + 1}, "malformed YAML: " + e.msg);
  }
}

YAML::Node LoadYamlFile(const std::string& path) {
  if (const std::string why = MissingReason(path); !why.empty()) throw InputError({path}, "file " + why);
  if (IsDirectory(path)) throw InputError({path}, "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path}, "cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return LoadYamlString(text.str(), path);
}

void ApplyOverride(YAML::Node root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError("--set '" + assignment + "': expected key.path=value");
  }
  const std::string path = assignment.substr(0, eq);
  const std::string value_text = assignment.substr(eq + 1);
  YAML::Node value;
  try {
    value = YAML::Load(value_text);
  } catch (const YAML::Exception& e) {
    throw InputError("--set '" + assignment + "': value is not valid YAML: " + e.msg);
  }
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string p; std::getline(ss, p, '.');) {
    if (p.empty()) throw InputError("--set '" + assignment + "': empty component in key path");
    parts.push_back(p);
  }
  YAML::Node cur = root;
  std::string walked;
  for (size_t i = 0; i < parts.size(); ++i) {
    const std::string& p = parts[i];
    const bool last = i + 1 == parts.size();
    walked += (walked.empty() ? "" : ".") + p;
    if (cur.IsSequence()) {
      size_t idx = 0;
      try {
        size_t used = 0;
        idx = std::stoul(p, &used);
        if (used != p.size()) throw std::invalid_argument(p);
      } catch (const std::exception&) {
        throw InputError("--set '" + assignment + "': '" + walked + "' indexes a list: use a number");
      }
      if (idx >= cur.size()) {
        throw InputError("--set '" + assignment + "': '" + walked + "' is past the end of a list of " +
                         std::to_string(cur.size()));
      }
      if (last) {
        cur[idx] = value;
        return;
      }
      YAML::Node next = cur[idx];
      cur.reset(next);
    } else if (cur.IsMap() || cur.IsNull()) {
      if (last) {
        cur[p] = value;
        return;
      }
      YAML::Node next = cur[p];
      if (!next.IsDefined() || next.IsNull()) {
        cur[p] = YAML::Node(YAML::NodeType::Map);
        next = cur[p];
      }
      cur.reset(next);
    } else {
      throw InputError("--set '" + assignment + "': '" + walked + "' is a value, not a section");
    }
  }
}

}  // namespace tacsim
