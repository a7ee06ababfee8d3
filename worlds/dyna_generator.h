// Dynamic worlds of the DynaBARN family, generated from a seed that reproduces them bit for bit
// (DynaBARN's own generator, aninair1905/DynaBARN @ 791d977 create_plugin_polynomial.py and
// polynomial_fit.py, never seeds Python's `random`; its 60 published worlds' motion exists
// only in compiled Gazebo-9 plugins). The procedure follows that generator:
//
// - the arena: walls at x = -10 (0.5 x 20 m) and y = +-10 (20 x 0.5 m), open at x = +10; start
//   (11, 0) with BARN's harness's yaw 3.14, goal (-9, 0) within 1 m;
// - per obstacle (a cylinder of radius 0.5 m): a polynomial of order k through k + 1 random
//   integer points of [-10, 10]^2, sampled at 10 abscissae over [-10, 10] with its crossings of
//   y = +-10 and its values at x = +-10, kept inside the box, sorted by x, the first and last
//   points on the border (random border points when the curve does not reach it), the
//   whole reversed with probability 0.5; each segment's speed drawn from the grid min_speed,
//   min_speed + 0.1, ... below max_speed, weighted by a normal density around the
//   trajectory's mean speed (drawn in [min_speed, max_speed], rounded to 0.1) with its spread
//   (drawn in [min_spread, max_spread], rounded to 0.01);
// - the levels of the DynaBARN paper's tree: motion easy = order 1-2, mean speed 0.5-1.0 m/s,
//   spread 0.01-0.1; hard = order 3-4, 1.0-2.0 m/s, 0.1-0.2; count low = 5-10, high = 10-20;
//   easy = low count with easy motion, medium = low with hard or high with easy (even odds),
//   hard = high with hard.
//
// Stated choices where the generator leaves it open or is not reproducible: a draw whose
// abscissae repeat is drawn again (the interpolating polynomial is then unique; numpy's
// polyfit would return a least-squares fit); every real crossing of y = +-10 inside the box
// is kept (the generator keeps the crossings only when all of the polynomial's roots are real,
// and its y-list for y = -10 takes the length of the y = +10 roots); one obstacle per
// trajectory (the generator draws each world's obstacles from a pool of 200 trajectories).
#pragma once

#include <cstdint>
#include <string>

#include "worlds/moving_obstacle.h"
#include "worlds/world.h"

namespace barn {

enum class DynaLevel { kEasy, kMedium, kHard };

// "easy", "medium", "hard"; the parser throws std::invalid_argument naming the choices.
const char* DynaLevelName(DynaLevel level);
DynaLevel ParseDynaLevel(const std::string& name);

// The arena's start, goal and walls.
inline constexpr Pose2 kDynaStartPose{11.0, 0.0, 3.14};
inline constexpr Point2 kDynaGoal{-9.0, 0.0};
inline constexpr double kDynaObstacleRadius = 0.5;  // m

// World `index` of the set (level, seed): the arena and its moving obstacles, id
// DynaWorldId(level, seed, index, law).
World GenerateDynaWorld(DynaLevel level, uint64_t seed, int index, MotionLaw law);
// "dyna:LEVEL:SEED:INDEX" (with ":linear" for the linear motion law).
std::string DynaWorldId(DynaLevel level, uint64_t seed, int index, MotionLaw law);

}  // namespace barn
