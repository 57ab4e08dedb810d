// log.csv reading by header name.
#include "src/io/log_table.h"

#include <gtest/gtest.h>

#include <cmath>

#include "src/yaml/yaml_reader.h"

namespace tacsim {
namespace {

TEST(LogTableTest, ColumnsByNameWithTextAndMissingCells) {
  const LogTable t = LogTable::Parse(
      "t_s,uav1.x_m,uav1.mode,uav1.r_m\r\n0,1.5,takeoff,\n0.5,-2e-3,\"enc,ircle\",2\n", "log");
  EXPECT_EQ(t.rows(), 2u);
  ASSERT_TRUE(t.Has("uav1.x_m"));
  EXPECT_FALSE(t.Has("uav1.u1"));
  EXPECT_EQ(t.Column("uav1.x_m"), (std::vector<double>{1.5, -2e-3}));
  EXPECT_EQ(t.TextColumn("uav1.mode")[1], "enc,ircle");  // quoted comma
  const auto r = t.Column("uav1.r_m");
  EXPECT_TRUE(std::isnan(r[0]));  // empty cell
  EXPECT_EQ(r[1], 2.0);
  EXPECT_TRUE(std::isnan(t.Column("uav1.mode")[0]));  // text read as number
  EXPECT_THROW(t.Column("nope"), InputError);
}

TEST(LogTableTest, RaggedRowsAndEmptyFilesAreErrors) {
  EXPECT_THROW(LogTable::Parse("a,b\n1,2\n3\n", "log"), InputError);
  EXPECT_THROW(LogTable::Parse("", "log"), InputError);
  EXPECT_THROW(LogTable::Parse("a,a\n1,2\n", "log"), InputError);
  EXPECT_THROW(LogTable::Load("/nonexistent/log.csv"), InputError);
}

}  // namespace
}  // namespace tacsim
