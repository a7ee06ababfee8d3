#include "worlds/sdf_world_file.h"

#include <tinyxml2.h>
#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/npy.h"

namespace barn {
namespace {

[[noreturn]] void Fail(const std::string& source, const std::string& what) {
  throw std::runtime_error(source + ": " + what);
}

// Parses "x y z roll pitch yaw" (SDF pose); missing trailing values default to 0.
Pose2 ParsePose(const char* text, const std::string& source, const std::string& model) {
  double v[6] = {0, 0, 0, 0, 0, 0};
  std::istringstream stream(text ? text : "");
  int count = 0;
  while (count < 6 && stream >> v[count]) ++count;
  if (count < 2 || !std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[5])) {
    Fail(source, "model '" + model + "' has a malformed <pose> '" + (text ? text : "") + "'");
  }
  return {v[0], v[1], v[5]};
}

double ParsePositive(const char* text, const std::string& source, const std::string& what) {
  char* end = nullptr;
  const double value = text ? std::strtod(text, &end) : NAN;
  if (!text || end == text || !std::isfinite(value) || value <= 0) {
    Fail(source, what + " must be a positive number, got '" + (text ? text : "") + "'");
  }
  return value;
}

const tinyxml2::XMLElement* CollisionGeometry(const tinyxml2::XMLElement* model) {
  const auto* link = model->FirstChildElement("link");
  if (!link) return nullptr;
  const auto* collision = link->FirstChildElement("collision");
  if (!collision) return nullptr;
  return collision->FirstChildElement("geometry");
}

}  // namespace

std::string GunzipBytes(const std::string& compressed, const std::string& source) {
  z_stream stream{};
  // 16 + MAX_WBITS: accept the gzip wrapper only.
  if (inflateInit2(&stream, 16 + MAX_WBITS) != Z_OK) Fail(source, "cannot start gzip decoder");
  stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(compressed.data()));
  stream.avail_in = static_cast<uInt>(compressed.size());
  std::string out;
  char buffer[1 << 16];
  int status = Z_OK;
  while (status != Z_STREAM_END) {
    stream.next_out = reinterpret_cast<Bytef*>(buffer);
    stream.avail_out = sizeof(buffer);
    status = inflate(&stream, Z_NO_FLUSH);
    if (status != Z_OK && status != Z_STREAM_END) {
      inflateEnd(&stream);
      Fail(source,
           std::string("corrupt gzip data (") + (stream.msg ? stream.msg : "truncated") + ")");
    }
    out.append(buffer, sizeof(buffer) - stream.avail_out);
    if (status == Z_OK && stream.avail_in == 0 && stream.avail_out != 0) {
      inflateEnd(&stream);
      Fail(source, "gzip data is truncated");
    }
  }
  inflateEnd(&stream);
  return out;
}

SdfObstacles ParseSdfWorld(const std::string& xml, const std::string& source) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
    Fail(source, std::string("not valid XML: ") + doc.ErrorStr());
  }
  const auto* sdf = doc.FirstChildElement("sdf");
  const auto* world = sdf ? sdf->FirstChildElement("world") : nullptr;
  if (!world) Fail(source, "no <sdf><world> element");

  SdfObstacles obstacles;
  // Only the world's own <model> children: the <state> section repeats the poses.
  for (const auto* model = world->FirstChildElement("model"); model;
       model = model->NextSiblingElement("model")) {
    const std::string name = model->Attribute("name") ? model->Attribute("name") : "";
    const auto* geometry = CollisionGeometry(model);
    if (!geometry) Fail(source, "model '" + name + "' has no link/collision/geometry");
    if (geometry->FirstChildElement("plane")) continue;  // the ground
    const auto* pose_element = model->FirstChildElement("pose");
    const Pose2 pose = ParsePose(pose_element ? pose_element->GetText() : "0 0", source, name);
    if (const auto* cylinder = geometry->FirstChildElement("cylinder")) {
      const auto* radius = cylinder->FirstChildElement("radius");
      obstacles.cylinders.push_back({{pose.x, pose.y},
                                     ParsePositive(radius ? radius->GetText() : nullptr, source,
                                                   "model '" + name + "' cylinder radius")});
    } else if (const auto* box = geometry->FirstChildElement("box")) {
      const auto* size = box->FirstChildElement("size");
      std::istringstream stream(size && size->GetText() ? size->GetText() : "");
      double sx = 0, sy = 0;
      if (!(stream >> sx >> sy) || !(sx > 0) || !(sy > 0) || !std::isfinite(sx) ||
          !std::isfinite(sy)) {
        Fail(source, "model '" + name + "' has a malformed box <size>");
      }
      for (const WallSegment& face : BoxFaces(pose, sx, sy)) obstacles.walls.push_back(face);
    } else {
      Fail(source,
           "model '" + name + "' has a collision geometry other than cylinder, box or plane");
    }
  }
  return obstacles;
}

SdfObstacles ReadSdfWorldFile(const std::string& path) {
  std::string bytes = ReadFileBytes(path);
  if (bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1f &&
      static_cast<unsigned char>(bytes[1]) == 0x8b) {
    bytes = GunzipBytes(bytes, path);
  }
  return ParseSdfWorld(bytes, path);
}

void WriteSdfWorldFile(const std::string& path, const std::vector<Cylinder>& cylinders) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << "<sdf version='1.6'>\n  <world name='default'>\n"
         "    <model name='ground_plane'>\n      <static>1</static>\n"
         "      <link name='link'>\n        <collision name='collision'>\n"
         "          <geometry><plane><normal>0 0 1</normal><size>100 "
         "100</size></plane></geometry>\n"
         "        </collision>\n      </link>\n    </model>\n";
  char pose[128];
  for (size_t k = 0; k < cylinders.size(); ++k) {
    std::snprintf(pose, sizeof(pose), "%.6f %.6f 0.000000 0.000000 0.000000 0.000000",
                  cylinders[k].center.x, cylinders[k].center.y);
    char radius[32];
    std::snprintf(radius, sizeof(radius), "%.6f", cylinders[k].radius);
    out << "    <model name='unit_cylinder_" << k << "'>\n      <static>1</static>\n"
        << "      <pose frame=''>" << pose << "</pose>\n      <link name='link'>\n"
        << "        <collision name='collision'>\n          <geometry><cylinder><radius>" << radius
        << "</radius><length>1</length></cylinder></geometry>\n        </collision>\n"
        << "        <visual name='visual'>\n          <geometry><cylinder><radius>" << radius
        << "</radius><length>1</length></cylinder></geometry>\n        </visual>\n"
        << "      </link>\n    </model>\n";
  }
  out << "  </world>\n</sdf>\n";
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace barn
