#include "worlds/sdf_world_file.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <fstream>

#include "common/npy.h"
#include "tests/cpp/test_data.h"

namespace barn {
namespace {

std::string Gzip(const std::string& data) {
  z_stream stream{};
  deflateInit2(&stream, 9, Z_DEFLATED, 16 + MAX_WBITS, 8, Z_DEFAULT_STRATEGY);
  std::string out(deflateBound(&stream, data.size()), '\0');
  stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  stream.avail_in = static_cast<uInt>(data.size());
  stream.next_out = reinterpret_cast<Bytef*>(out.data());
  stream.avail_out = static_cast<uInt>(out.size());
  deflate(&stream, Z_FINISH);
  out.resize(stream.total_out);
  deflateEnd(&stream);
  return out;
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

const char* kTwoModels =
    "<sdf version='1.6'><world name='default'>"
    "<model name='ground_plane'><link name='link'><collision name='c'><geometry><plane/>"
    "</geometry></collision></link></model>"
    "<model name='unit_cylinder_0'><pose frame=''>-0.075 0.075 0 0 0 0</pose><link name='link'>"
    "<collision name='c'><geometry><cylinder><radius>0.075</radius><length>1</length></cylinder>"
    "</geometry></collision></link></model>"
    "<model name='wall'><pose>0 10 0 0 0 0</pose><link name='link'><collision name='c'>"
    "<geometry><box><size>20 0.5 1</size></box></geometry></collision></link></model>"
    "<state world_name='default'><model name='unit_cylinder_0'><pose>9 9 0 0 0 0</pose></model>"
    "</state></world></sdf>";

TEST(SdfWorldFileTest, ReadsCylindersAndBoxFacesButNotTheStateSection) {
  const SdfObstacles obstacles = ParseSdfWorld(kTwoModels, "two.world");
  ASSERT_EQ(obstacles.cylinders.size(), 1u);
  EXPECT_DOUBLE_EQ(obstacles.cylinders[0].center.x, -0.075);
  EXPECT_DOUBLE_EQ(obstacles.cylinders[0].center.y, 0.075);
  EXPECT_DOUBLE_EQ(obstacles.cylinders[0].radius, 0.075);
  ASSERT_EQ(obstacles.walls.size(), 4u);
  EXPECT_DOUBLE_EQ(obstacles.walls[0].a.x, -10);
  EXPECT_DOUBLE_EQ(obstacles.walls[0].a.y, 9.75);
}

TEST(SdfWorldFileTest, PlainAndGzippedFilesReadTheSame) {
  testing::TempDir dir;
  WriteText((dir.path() / "w.world").string(), kTwoModels);
  WriteText((dir.path() / "w.world.gz").string(), Gzip(kTwoModels));
  const SdfObstacles plain = ReadSdfWorldFile((dir.path() / "w.world").string());
  const SdfObstacles zipped = ReadSdfWorldFile((dir.path() / "w.world.gz").string());
  ASSERT_EQ(plain.cylinders.size(), zipped.cylinders.size());
  EXPECT_EQ(plain.cylinders[0].center.x, zipped.cylinders[0].center.x);
}

TEST(SdfWorldFileTest, WrittenWorldReadsBack) {
  testing::TempDir dir;
  const std::string file = (dir.path() / "out.world").string();
  WriteSdfWorldFile(file, {{{1.5, -2.25}, 0.075}, {{0, 7}, 0.5}});
  const SdfObstacles read = ReadSdfWorldFile(file);
  ASSERT_EQ(read.cylinders.size(), 2u);
  EXPECT_DOUBLE_EQ(read.cylinders[0].center.y, -2.25);
  EXPECT_DOUBLE_EQ(read.cylinders[1].radius, 0.5);
}

void ExpectErrorMentions(const std::string& xml, const std::string& needle) {
  try {
    ParseSdfWorld(xml, "bad.world");
    FAIL() << "expected an error mentioning " << needle;
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("bad.world"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find(needle), std::string::npos) << error.what();
  }
}

TEST(SdfWorldFileTest, MalformedFilesNameTheProblem) {
  ExpectErrorMentions("<sdf><world>", "not valid XML");
  ExpectErrorMentions("<sdf version='1.6'></sdf>", "no <sdf><world>");
  ExpectErrorMentions(
      "<sdf><world><model name='unit_cylinder_3'><pose>a b</pose><link><collision><geometry>"
      "<cylinder><radius>0.075</radius></cylinder></geometry></collision></link></model></world></"
      "sdf>",
      "unit_cylinder_3");
  ExpectErrorMentions(
      "<sdf><world><model name='unit_cylinder_4'><pose>0 0 0 0 0 "
      "0</pose><link><collision><geometry>"
      "<cylinder><radius>-1</radius></cylinder></geometry></collision></link></model></world></"
      "sdf>",
      "radius");
  ExpectErrorMentions("<sdf><world><model name='m'><pose>0 0 0 0 0 0</pose></model></world></sdf>",
                      "no link/collision/geometry");
}

TEST(SdfWorldFileTest, CorruptGzipIsAnError) {
  testing::TempDir dir;
  std::string zipped = Gzip(kTwoModels);
  WriteText((dir.path() / "cut.world.gz").string(), zipped.substr(0, zipped.size() / 2));
  EXPECT_THROW(ReadSdfWorldFile((dir.path() / "cut.world.gz").string()), std::runtime_error);
}

}  // namespace
}  // namespace barn
