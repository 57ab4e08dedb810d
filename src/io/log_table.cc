#include "src/io/log_table.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

#include "src/common/error.h"

namespace tacsim {
namespace {

// Splits one CSV line. Supports double-quoted cells with "" escapes (mode strings could contain
// commas); trims a trailing '\r'.
std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(std::move(cell));
      cell.clear();
    } else if (c != '\r') {
      cell += c;
    }
  }
  out.push_back(std::move(cell));
  return out;
}

}  // namespace

LogTable LogTable::Load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path}, "cannot open log file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return Parse(ss.str(), path);
}

LogTable LogTable::Parse(const std::string& text, const std::string& source) {
  LogTable t;
  t.source_ = source;
  std::istringstream in(text);
  std::string line;
  size_t line_no = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    std::vector<std::string> cells = SplitCsvLine(line);
    if (!have_header) {
      t.names_ = cells;
      for (size_t i = 0; i < cells.size(); ++i) {
        if (!t.index_.emplace(cells[i], i).second) {
          throw InputError(source + ":" + std::to_string(line_no) + ": duplicate column '" +
                           cells[i] + "'");
        }
      }
      t.cells_.resize(cells.size());
      have_header = true;
      continue;
    }
    if (cells.size() != t.names_.size()) {
      throw InputError(source + ":" + std::to_string(line_no) + ": " +
                       std::to_string(cells.size()) + " cells, header has " +
                       std::to_string(t.names_.size()));
    }
    for (size_t i = 0; i < cells.size(); ++i) t.cells_[i].push_back(std::move(cells[i]));
    ++t.rows_;
  }
  if (!have_header) throw InputError({source}, "empty log (no header row)");
  return t;
}

std::vector<double> LogTable::Column(const std::string& name) const {
  const std::vector<std::string>& text = TextColumn(name);
  std::vector<double> out(text.size(), std::numeric_limits<double>::quiet_NaN());
  for (size_t i = 0; i < text.size(); ++i) {
    const char* b = text[i].c_str();
    char* e = nullptr;
    const double v = std::strtod(b, &e);
    if (e != b && *e == '\0') out[i] = v;
  }
  return out;
}

const std::vector<std::string>& LogTable::TextColumn(const std::string& name) const {
  auto it = index_.find(name);
  if (it == index_.end()) throw InputError({source_}, "no column '" + name + "'");
  return cells_[it->second];
}

}  // namespace tacsim
