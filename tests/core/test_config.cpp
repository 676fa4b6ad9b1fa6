// Strict YAML config reading: every error names file, line and key.
#include <gtest/gtest.h>

#include "motomu/core/config.hpp"

namespace motomu {
namespace {

ConfigMap parse(const std::string& text) { return ConfigMap(YAML::Load(text), "test.yaml"); }

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Config, ReadsNumbersStringsListsAndDefaults) {
  const ConfigMap m = parse("a: 1.5\nb: text\nc: [1, 2, 3]\nd: true\nn: {x: 2}\n");
  EXPECT_DOUBLE_EQ(m.number("a", 0.0, 0.0, 2.0), 1.5);
  EXPECT_EQ(m.string("b"), "text");
  EXPECT_EQ(m.numberList("c"), (std::vector<double>{1, 2, 3}));
  EXPECT_TRUE(m.boolean("d", false));
  EXPECT_DOUBLE_EQ(m.number("missing", 7.0), 7.0);
  const ConfigMap n = m.map("n");
  EXPECT_EQ(n.integer("x", 0, 0, 5), 2);
  n.finish();
  m.finish();
}

TEST(Config, AbsentOrNullSubMapIsEmpty) {
  const ConfigMap m = parse("present: {x: 1}\nnull_map:\n");
  const ConfigMap absent = m.map("absent");
  EXPECT_FALSE(absent.has("x"));
  EXPECT_DOUBLE_EQ(absent.number("x", 4.0), 4.0);
  absent.finish();
  m.map("null_map").finish();
  EXPECT_EQ(m.map("present").integer("x", 0, 0, 9), 1);
  m.finish();
  EXPECT_NE(messageOf([&] { parse("a: 3\n").map("a"); }).find("expected a mapping"),
            std::string::npos);
}

TEST(Config, UnknownKeyNamesFileLineAndKey) {
  const ConfigMap m = parse("a: 1\n\nspeling: 2\n");
  m.number("a");
  const std::string msg = messageOf([&] { m.finish(); });
  EXPECT_NE(msg.find("test.yaml:3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("key 'speling'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key"), std::string::npos) << msg;
}

TEST(Config, NestedKeysAreQualified) {
  const ConfigMap m = parse("outer:\n  inner: -3\n");
  const ConfigMap outer = m.map("outer");
  const std::string msg = messageOf([&] { outer.number("inner", 1.0, 0.0, 10.0); });
  EXPECT_NE(msg.find("test.yaml:2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("outer.inner"), std::string::npos) << msg;
  EXPECT_NE(msg.find("out of range [0, 10]"), std::string::npos) << msg;
}

TEST(Config, TypeErrorsSayWhatWasExpected) {
  const ConfigMap m = parse("a: abc\nb: [1, x]\nc: maybe\nd: 1.5\ne: nan\n");
  EXPECT_NE(messageOf([&] { m.number("a"); }).find("expected a number, got 'abc'"),
            std::string::npos);
  EXPECT_NE(messageOf([&] { m.numberList("b"); }).find("b[1]"), std::string::npos);
  EXPECT_NE(messageOf([&] { m.boolean("c", true); }).find("expected true or false"),
            std::string::npos);
  EXPECT_NE(messageOf([&] { m.integer("d", 0, 0, 9); }).find("expected an integer"),
            std::string::npos);
  EXPECT_NE(messageOf([&] { m.number("e"); }).find("finite"), std::string::npos);
  EXPECT_NE(messageOf([&] { m.string("zzz"); }).find("required string is missing"),
            std::string::npos);
}

TEST(Config, ChoiceListsTheAlternatives) {
  const ConfigMap m = parse("law: quadratic\n");
  const std::string msg = messageOf([&] { m.choice("law", "full", {"full", "linear"}); });
  EXPECT_NE(msg.find("expected one of {full, linear}, got 'quadratic'"), std::string::npos) << msg;
}

TEST(Config, MissingFileAndSyntaxErrorsNameTheFile) {
  EXPECT_NE(messageOf([] { loadYamlFile("/nonexistent/x.yaml"); }).find("/nonexistent/x.yaml"),
            std::string::npos);
  const std::string path = testing::TempDir() + "/broken.yaml";
  {
    FILE* f = fopen(path.c_str(), "w");
    fputs("a: 1\nb: [1, 2\n", f);
    fclose(f);
  }
  const std::string msg = messageOf([&] { loadYamlFile(path); });
  EXPECT_NE(msg.find("broken.yaml:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("invalid YAML"), std::string::npos) << msg;
}

TEST(Config, NonMappingRootIsRejected) {
  const std::string msg = messageOf([] { ConfigMap(YAML::Load("- 1\n- 2\n"), "list.yaml"); });
  EXPECT_NE(msg.find("expected a mapping"), std::string::npos) << msg;
}

TEST(Config, PathsResolveRelativeToTheConfigFile) {
  const ConfigMap m(YAML::Load("bike: ../bikes/b.yaml\nabs: /tmp/x\n"), "/a/b/c/suite.yaml");
  EXPECT_EQ(m.path("bike"), "/a/b/bikes/b.yaml");
  EXPECT_EQ(m.path("abs"), "/tmp/x");
}

}  // namespace
}  // namespace motomu
