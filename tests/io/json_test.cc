// The small JSON reader against hand-written documents (values known by construction).
#include "src/io/json.h"

#include <gtest/gtest.h>

#include <cmath>

#include "src/yaml/yaml_reader.h"

namespace tacsim {
namespace {

TEST(JsonTest, ParsesNestedDocumentsKeepingKeyOrder) {
  const JsonValue v = ParseJson(R"({"b": 1.5e2, "a": [true, false, null, "x\"\u00e9\n"],
                                    "c": {"d": -0.25}})");
  ASSERT_TRUE(v.IsObject());
  ASSERT_EQ(v.members().size(), 3u);
  EXPECT_EQ(v.members()[0].first, "b");  // writer's order, not sorted
  EXPECT_EQ(v.NumberAt("b"), 150.0);
  const JsonValue* a = v.Find("a");
  ASSERT_TRUE(a && a->IsArray());
  ASSERT_EQ(a->items().size(), 4u);
  EXPECT_TRUE(a->items()[0].AsBool());
  EXPECT_TRUE(a->items()[2].IsNull());
  EXPECT_EQ(a->items()[3].AsString(), "x\"\xc3\xa9\n");  // U+00E9 as UTF-8
  EXPECT_EQ(v.Find("c")->NumberAt("d"), -0.25);
  EXPECT_FALSE(v.NumberAt("a").has_value());  // wrong type -> nullopt
  EXPECT_FALSE(v.StringAt("zz").has_value());
}

TEST(JsonTest, SurrogatePairsAndNonFiniteNumbers) {
  EXPECT_EQ(ParseJson(R"("\ud83d\ude00")").AsString(), "\xf0\x9f\x98\x80");  // U+1F600
  EXPECT_TRUE(std::isnan(ParseJson("NaN").AsNumber()));
  EXPECT_EQ(ParseJson("-Infinity").AsNumber(), -INFINITY);
}

TEST(JsonTest, MalformedInputNamesLineAndColumn) {
  try {
    ParseJson("{\n  \"a\": 1,\n  \"b\" 2\n}", "m.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("m.json: JSON error at line 3 col 7"), std::string::npos)
        << e.what();
  }
  for (const char* bad : {"", "[1,]", "{\"a\":}", "\"open", "01x", "[1] 2", "tru"}) {
    EXPECT_THROW(ParseJson(bad), InputError) << bad;
  }
}

}  // namespace
}  // namespace tacsim
