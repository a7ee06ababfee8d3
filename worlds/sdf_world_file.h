// Gazebo SDF world files as the BARN dataset ships them: `world_N.world`, plain or gzipped,
// one static model per obstacle cylinder (`unit_cylinder_K`, pose + cylinder geometry).
#pragma once

#include <string>
#include <vector>

#include "common/geometry.h"

namespace barn {

struct SdfObstacles {
  std::vector<Cylinder> cylinders;
  std::vector<WallSegment> walls;  // the four faces of each box model
};

// Reads a world file; gzip is detected by its magic bytes, not by the name. Models with a
// cylinder collision become cylinders, box models become wall faces, planes are ground.
// Throws std::runtime_error naming the file and the model that is malformed.
SdfObstacles ReadSdfWorldFile(const std::string& path);
SdfObstacles ParseSdfWorld(const std::string& xml, const std::string& source);

// Writes a Gazebo-loadable SDF 1.6 world with a ground plane and one static
// `unit_cylinder_K` model per cylinder (1 m tall), the layout BARN's files have.
void WriteSdfWorldFile(const std::string& path, const std::vector<Cylinder>& cylinders);

// Decompresses gzip data; throws naming `source` when the stream is corrupt.
std::string GunzipBytes(const std::string& compressed, const std::string& source);

}  // namespace barn
