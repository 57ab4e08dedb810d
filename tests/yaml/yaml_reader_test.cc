#include "src/yaml/yaml_reader.h"

#include <gtest/gtest.h>

namespace tacsim {
namespace {

YamlMap FromText(const std::string& text) { return YamlMap(YAML::Load(text), "test.yaml", ""); }

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(YamlReaderTest, ReadsValuesAndDefaults) {
  YamlMap m = FromText("a: 1.5\nb: [1, 2, 3]\nname: x\n");
  EXPECT_DOUBLE_EQ(m.Number("a", std::nullopt), 1.5);
  EXPECT_DOUBLE_EQ(m.Number("missing", 7.0), 7.0);
  EXPECT_EQ(m.Vec3("b", std::nullopt), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(m.String("name", std::nullopt), "x");
  EXPECT_NO_THROW(m.Finish());
}

TEST(YamlReaderTest, UnknownKeyNamesLineAndSuggestsClosest) {
  YamlMap m = FromText("radius_m: 1\nraduis_m: 2\n");
  m.Number("radius_m", 1.0);
  const std::string err = ErrorOf([&] { m.Finish(); });
  EXPECT_NE(err.find("test.yaml:2"), std::string::npos) << err;
  EXPECT_NE(err.find("raduis_m"), std::string::npos) << err;
  EXPECT_NE(err.find("did you mean 'radius_m'"), std::string::npos) << err;
}

// An error's file, line, key path and message are data; what() is composed from them.
TEST(YamlReaderTest, ErrorsCarryFileLineKeyAndMessageAsData) {
  YamlMap root = FromText("a: 1\nsection:\n  r: -1\n  raduis: 2\n");
  root.Number("a", std::nullopt);
  YamlMap section = root.Map("section");
  try {
    section.Number("r", std::nullopt, Range::Positive());
    ADD_FAILURE() << "r = -1 was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "test.yaml");
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.key_path(), "section.r");
    EXPECT_EQ(e.message().rfind("must be > 0", 0), 0u) << e.message();
    EXPECT_EQ(std::string(e.what()), "test.yaml:3: key 'section.r': " + e.message());
  }
  try {
    section.Finish();
    ADD_FAILURE() << "the unknown key was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 4);
    EXPECT_EQ(e.key_path(), "section.raduis");
    EXPECT_EQ(e.message(), "unknown key; valid here: r");
  }
  try {
    LoadYamlString("a: 1\nb: [1, 2\n", "bad.yaml");
    ADD_FAILURE() << "malformed YAML was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "bad.yaml");
    EXPECT_GT(e.line(), 1);
    EXPECT_GT(e.where().column, 0);
    EXPECT_EQ(e.key_path(), "");
    EXPECT_EQ(std::string(e.what()), "bad.yaml:" + std::to_string(e.line()) + ":" +
                                         std::to_string(e.where().column) + ": " + e.message());
  }
}

// Context is added as data: the outer location replaces the inner one, whose text becomes the
// message; an empty outer location changes nothing.
TEST(YamlReaderTest, AnErrorSeenFromTheKeyThatReferredToItsFile) {
  const InputError inner({"m.xml", 4}, "invalid MJCF: bad");
  const InputError outer = inner.Within({"s.yaml", 9, 0, "vehicles.0.model"});
  EXPECT_EQ(outer.file(), "s.yaml");
  EXPECT_EQ(outer.line(), 9);
  EXPECT_EQ(outer.key_path(), "vehicles.0.model");
  EXPECT_EQ(outer.message(), "m.xml:4: invalid MJCF: bad");
  EXPECT_EQ(std::string(outer.what()), "s.yaml:9: key 'vehicles.0.model': m.xml:4: invalid MJCF: bad");
  EXPECT_EQ(std::string(inner.Within({}).what()), inner.what());
  EXPECT_EQ(std::string(InputError("no place").what()), "no place");
  EXPECT_EQ(InputError("no place").file(), "");
}

TEST(YamlReaderTest, RangeTypeAndFinitenessErrors) {
  YamlMap m = FromText("r: -1\ns: abc\nt: .nan\nu: 2.5\n");
  EXPECT_NE(ErrorOf([&] { m.Number("r", std::nullopt, Range::Positive()); }).find("must be > 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { m.Number("s", std::nullopt); }).find("expected a number"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { m.Number("t", std::nullopt); }).find("finite"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { m.Integer("u", std::nullopt); }).find("integer"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { m.Number("absent", std::nullopt); }).find("missing"), std::string::npos);
}

TEST(YamlReaderTest, NestedPathsAppearInMessages) {
  YamlMap root = FromText("vehicles:\n  - name: a\n    tactic:\n      type: hover\n      bad: 1\n");
  auto list = root.MapList("vehicles");
  ASSERT_EQ(list.size(), 1u);
  YamlMap t = list[0].Map("tactic");
  t.String("type", std::nullopt);
  const std::string err = ErrorOf([&] { t.Finish(); });
  EXPECT_NE(err.find("vehicles.0.tactic.bad"), std::string::npos) << err;
  EXPECT_NE(err.find("test.yaml:5"), std::string::npos) << err;
}

TEST(YamlReaderTest, OverridesSetNestedAndListValues) {
  YAML::Node root = YAML::Load("a: {b: 1}\nl: [{x: 1}, {x: 2}]\n");
  ApplyOverride(root, "a.b=3.5");
  ApplyOverride(root, "l.1.x=9");
  ApplyOverride(root, "a.c=[1, 2]");
  EXPECT_DOUBLE_EQ(root["a"]["b"].as<double>(), 3.5);
  EXPECT_EQ(root["l"][1]["x"].as<int>(), 9);
  EXPECT_EQ(root["a"]["c"].size(), 2u);
  EXPECT_THROW(ApplyOverride(root, "l.5.x=1"), InputError);
  EXPECT_THROW(ApplyOverride(root, "novalue"), InputError);
  EXPECT_THROW(ApplyOverride(root, "a.b.c=1"), InputError);
}

TEST(YamlReaderTest, AllowedStringsSuggest) {
  YamlMap m = FromText("motion: statonary\n");
  const std::string err =
      ErrorOf([&] { m.String("motion", std::nullopt, {"stationary", "line", "sine"}); });
  EXPECT_NE(err.find("did you mean 'stationary'"), std::string::npos) << err;
}

}  // namespace
}  // namespace tacsim
