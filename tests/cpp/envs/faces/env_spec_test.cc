#include "envs/faces/env_spec.h"

#include <gtest/gtest.h>

#include <cmath>

namespace barn {
namespace {

const std::vector<ConfigFieldSpec> kFields = {{"speed", 1.5, "m/s", ""},
                                              {"count", int64_t{3}, "1", ""},
                                              {"name", std::string("x"), "", ""},
                                              {"flag", false, "", ""},
                                              {"list", std::vector<double>{1, 2}, "", ""}};

TEST(EnvSpecTest, DefaultsAndOverrides) {
  const ConfigMap values{{"speed", int64_t{2}}, {"name", std::string("y")}};
  const ConfigReader read(kFields, values);
  EXPECT_DOUBLE_EQ(read.Float("speed"), 2.0);  // an int is a valid float
  EXPECT_EQ(read.Int("count"), 3);
  EXPECT_EQ(read.String("name"), "y");
  EXPECT_FALSE(read.Bool("flag"));
  EXPECT_EQ(read.FloatList("list"), (std::vector<double>{1, 2}));
}

TEST(EnvSpecTest, UnknownKeysAndWrongTypesAreNamed) {
  try {
    ConfigReader(kFields, {{"sped", 1.0}});
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("'sped'"), std::string::npos);
    EXPECT_NE(std::string(error.what()).find("speed"), std::string::npos);  // lists the known keys
  }
  const ConfigMap values{
      {"count", 2.5}, {"speed", std::string("fast")}, {"list", std::vector<double>{NAN}}};
  const ConfigReader read(kFields, values);
  EXPECT_THROW(read.Int("count"), std::invalid_argument);
  try {
    read.Float("speed");
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("got a string"), std::string::npos);
  }
  EXPECT_THROW(read.FloatList("list"), std::invalid_argument);
}

TEST(EnvSpecTest, ArraySizesAndNames) {
  ArraySpec waypoints;
  waypoints.shape = {5, 3};
  EXPECT_EQ(waypoints.size(), 15);
  ArraySpec scalar;
  scalar.dtype = DType::kFloat64;
  EXPECT_EQ(scalar.size(), 1);
  EXPECT_STREQ(DTypeName(DType::kFloat32), "float32");
  EXPECT_STREQ(ConfigTypeName(ConfigValue{std::vector<std::string>{}}), "string list");
}

}  // namespace
}  // namespace barn
