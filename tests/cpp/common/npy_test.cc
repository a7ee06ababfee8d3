#include "common/npy.h"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/cpp/test_data.h"

namespace barn {
namespace {

TEST(NpyTest, Int64RoundTripKeepsShapeAndValues) {
  testing::TempDir dir;
  const std::string file = (dir.path() / "a.npy").string();
  WriteNpyInt64(file, {2, 3}, {1, -2, 3, 4, 5, 1LL << 40});
  const NpyArray array = ReadNpyFile(file);
  ASSERT_EQ(array.shape, (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(array.values, (std::vector<double>{1, -2, 3, 4, 5, static_cast<double>(1LL << 40)}));
}

TEST(NpyTest, OneDimensionalFloat64RoundTrip) {
  testing::TempDir dir;
  const std::string file = (dir.path() / "m.npy").string();
  WriteNpyFloat64(file, {3}, {0.5, -1.25, 3.675948});
  const NpyArray array = ReadNpyFile(file);
  ASSERT_EQ(array.shape, (std::vector<int64_t>{3}));
  EXPECT_EQ(array.values[2], 3.675948);
}

TEST(NpyTest, HeaderIsPaddedToSixtyFourBytes) {
  testing::TempDir dir;
  const std::string file = (dir.path() / "a.npy").string();
  WriteNpyInt64(file, {30, 30}, std::vector<int64_t>(900, 0));
  const std::string bytes = ReadFileBytes(file);
  EXPECT_EQ((bytes.size() - 900 * 8) % 64, 0u);
  EXPECT_EQ(bytes[bytes.size() - 900 * 8 - 1], '\n');
}

TEST(NpyTest, BadMagicIsRejectedNamingTheSource) {
  try {
    ParseNpy("not an npy file at all", "x.npy");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("x.npy"), std::string::npos);
    EXPECT_NE(std::string(error.what()).find("magic"), std::string::npos);
  }
}

TEST(NpyTest, TruncatedDataIsRejected) {
  testing::TempDir dir;
  const std::string file = (dir.path() / "a.npy").string();
  WriteNpyInt64(file, {4}, {1, 2, 3, 4});
  const std::string bytes = ReadFileBytes(file);
  EXPECT_THROW(ParseNpy(bytes.substr(0, bytes.size() - 3), "cut.npy"), std::runtime_error);
}

TEST(NpyTest, UnsupportedDtypeAndHugeShapeAreRejected) {
  std::string header = "{'descr': '<c16', 'fortran_order': False, 'shape': (2,), }";
  std::string bytes = std::string("\x93NUMPY\x01\x00", 8) +
                      std::string(1, static_cast<char>(header.size())) + std::string(1, '\0') +
                      header;
  EXPECT_THROW(ParseNpy(bytes, "c.npy"), std::runtime_error);
  header = "{'descr': '<i8', 'fortran_order': False, 'shape': (99999999999, 99999999999), }";
  bytes = std::string("\x93NUMPY\x01\x00", 8) + std::string(1, static_cast<char>(header.size())) +
          std::string(1, '\0') + header;
  EXPECT_THROW(ParseNpy(bytes, "huge.npy"), std::runtime_error);
}

TEST(NpyTest, MissingFileNamesThePath) {
  try {
    ReadNpyFile("/nonexistent/grid_7.npy");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent/grid_7.npy"), std::string::npos);
  }
}

}  // namespace
}  // namespace barn
