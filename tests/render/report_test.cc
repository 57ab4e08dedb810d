// `tacsim report`: figures exist and are valid PNG images of the requested size, only the figures
// whose columns exist are drawn, and report.md carries the metrics tables and the figures.
#include "src/render/report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include "src/yaml/yaml_reader.h"
#include "tests/render/render_test_util.h"

namespace tacsim::render {
namespace {

// Width and height from a PNG file: the 8-byte signature, then the IHDR chunk (length 13,
// type "IHDR", big-endian width and height) per the PNG specification (RFC 2083, 3.1 and 4.1.1).
bool ReadPngSize(const std::string& path, uint32_t* w, uint32_t* h) {
  std::ifstream in(path, std::ios::binary);
  unsigned char b[24];
  if (!in.read(reinterpret_cast<char*>(b), 24)) return false;
  const unsigned char kSig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!std::equal(kSig, kSig + 8, b)) return false;
  if (b[8] != 0 || b[9] != 0 || b[10] != 0 || b[11] != 13) return false;
  if (std::string(reinterpret_cast<char*>(b + 12), 4) != "IHDR") return false;
  *w = (uint32_t{b[16]} << 24) | (uint32_t{b[17]} << 16) | (uint32_t{b[18]} << 8) | b[19];
  *h = (uint32_t{b[20]} << 24) | (uint32_t{b[21]} << 16) | (uint32_t{b[22]} << 8) | b[23];
  return true;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

bool Contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

TEST(ReportTest, WritesValidFiguresAndMarkdown) {
  const std::string dir = testing::MakeTempDir("report");
  testing::WriteSyntheticRun(dir, 10.0, /*mpc_columns=*/true);
  ReportOptions o;
  o.width_px = 400;
  o.height_px = 300;
  const ReportResult r = WriteReport(dir, o);
  for (const char* name : {"trajectories", "radius", "omega", "separation", "distances", "speeds",
                           "altitude", "mpc_cost", "mpc_inputs"}) {
    EXPECT_TRUE(Contains(r.figures, name)) << name;
  }
  for (const auto& f : r.figures) {
    uint32_t w = 0, h = 0;
    ASSERT_TRUE(ReadPngSize(dir + "/figures/" + f + ".png", &w, &h)) << f;
    EXPECT_EQ(w, 400u) << f;
    EXPECT_EQ(h, 300u) << f;
    EXPECT_GT(std::filesystem::file_size(dir + "/figures/" + f + ".png"), 2000u) << f;
    EXPECT_NE(ReadText(dir + "/figures/" + f + ".svg").find("<svg"), std::string::npos) << f;
  }
  const std::string md = ReadText(r.markdown_path);
  EXPECT_NE(md.find("radius_err_ss_pct"), std::string::npos);
  EXPECT_NE(md.find("min_pair_distance_m"), std::string::npos);
  EXPECT_NE(md.find("| uav1 | 2.5 |"), std::string::npos);  // per-vehicle row
  EXPECT_NE(md.find("![Radius to the target](figures/radius.png)"), std::string::npos);
}

// The gnuplot data blocks of figures/NAME.dat: one vector of (x, y) per series.
std::vector<std::vector<std::pair<double, double>>> DatBlocks(const std::string& path) {
  std::vector<std::vector<std::pair<double, double>>> blocks(1);
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) {
      if (!blocks.back().empty()) blocks.emplace_back();
      continue;
    }
    std::istringstream row(line);
    std::string x, y;
    row >> x >> y;
    blocks.back().push_back({std::stod(x), y == "NaN" ? std::nan("") : std::stod(y)});
  }
  if (blocks.back().empty()) blocks.pop_back();
  return blocks;
}

// The plotted data are the run's: the synthetic log's three vehicles circle at r = 2 m,
// 0.5 rad/s, 2 pi / 3 apart (render_test_util.h), over 0 ... 10 s, references 2 m and 0.5.
TEST(ReportTest, FiguresPlotTheRunsData) {
  const std::string dir = testing::MakeTempDir("report_data");
  testing::WriteSyntheticRun(dir, 10.0, /*mpc_columns=*/true);
  ReportOptions o;
  o.svg = false;
  WriteReport(dir, o);
  const struct { const char* name; size_t blocks; double value, tol; } expect[] = {
      {"radius", 4, 2.0, 1e-4},  // three vehicles + one shared reference
      {"omega", 4, 0.5, 1e-3},
      {"separation", 4, 2 * M_PI / 3, 1e-4}};  // three vehicles + the 2 pi / N line
  for (const auto& e : expect) {
    const auto blocks = DatBlocks(dir + "/figures/" + e.name + ".dat");
    ASSERT_EQ(blocks.size(), e.blocks) << e.name;
    for (size_t b = 0; b < blocks.size(); ++b) {
      ASSERT_GE(blocks[b].size(), 2u) << e.name << " block " << b;
      EXPECT_NEAR(blocks[b].front().first, 0.0, 1e-9) << e.name << " block " << b;
      EXPECT_NEAR(blocks[b].back().first, 10.0, 1e-9) << e.name << " block " << b;
      for (const auto& [x, y] : blocks[b]) EXPECT_NEAR(y, e.value, e.tol) << e.name << " block " << b << " t " << x;
    }
    // The vehicles' series have every log row (10 Hz for 10 s).
    EXPECT_EQ(blocks[0].size(), 101u) << e.name;
  }
  // The MPC cost is uav0's logged column, 1 / (1 + t).
  const auto cost = DatBlocks(dir + "/figures/mpc_cost.dat");
  ASSERT_EQ(cost.size(), 1u);
  for (const auto& [x, y] : cost[0]) EXPECT_NEAR(y, 1.0 / (1.0 + x), 1e-6) << x;
}

TEST(ReportTest, OnlyFiguresWhoseColumnsExist) {
  const std::string dir = testing::MakeTempDir("report_nompc");
  testing::WriteSyntheticRun(dir, 3.0, /*mpc_columns=*/false);
  ReportOptions o;
  o.width_px = 320;
  o.height_px = 240;
  o.svg = false;
  const ReportResult r = WriteReport(dir, o);
  EXPECT_TRUE(Contains(r.figures, "radius"));
  EXPECT_FALSE(Contains(r.figures, "mpc_cost"));
  EXPECT_FALSE(Contains(r.figures, "mpc_inputs"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/figures/mpc_cost.png"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/figures/radius.svg"));
}

TEST(ReportTest, MissingRunIsBadInput) {
  EXPECT_THROW(WriteReport("/nonexistent/run", ReportOptions{}), InputError);
}

}  // namespace
}  // namespace tacsim::render
