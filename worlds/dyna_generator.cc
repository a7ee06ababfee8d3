#include "worlds/dyna_generator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "common/random.h"

namespace barn {
namespace {

constexpr double kBox = 10.0;  // m, the obstacles' box is [-10, 10]^2

struct Motion {
  int min_order, max_order;
  double min_speed, max_speed;    // m/s
  double min_spread, max_spread;  // m/s
};
constexpr Motion kEasyMotion{1, 2, 0.5, 1.0, 0.01, 0.1};
constexpr Motion kHardMotion{3, 4, 1.0, 2.0, 0.1, 0.2};
struct Count {
  int low, high;
};
constexpr Count kLowCount{5, 10};
constexpr Count kHighCount{10, 20};

int UniformInt(Random& random, int low, int high) {  // inclusive, as Python's randint
  return low + static_cast<int>(random.Below(static_cast<uint64_t>(high - low + 1)));
}
double UniformReal(Random& random, double low, double high) {
  return low + (high - low) * random.Uniform();
}
double RoundTo(double value, double step) { return std::round(value / step) * step; }

// The interpolating polynomial through points with distinct abscissae (Lagrange form).
class Polynomial {
 public:
  explicit Polynomial(std::vector<Point2> through) : points_(std::move(through)) {}
  double operator()(double x) const {
    double sum = 0;
    for (size_t i = 0; i < points_.size(); ++i) {
      double term = points_[i].y;
      for (size_t j = 0; j < points_.size(); ++j) {
        if (j != i) term *= (x - points_[j].x) / (points_[i].x - points_[j].x);
      }
      sum += term;
    }
    return sum;
  }

 private:
  std::vector<Point2> points_;
};

// The abscissae in [-10, 10] where p(x) = level: sign changes on a fine grid, refined by
// bisection (a polynomial of order <= 4 crosses a level at most 4 times).
std::vector<double> Crossings(const Polynomial& p, double level) {
  constexpr int kSamples = 4000;
  std::vector<double> roots;
  double x0 = -kBox, f0 = p(x0) - level;
  for (int k = 1; k <= kSamples; ++k) {
    const double x1 = -kBox + 2 * kBox * k / kSamples, f1 = p(x1) - level;
    if (f0 == 0) {
      roots.push_back(x0);
    } else if (f0 * f1 < 0) {
      double a = x0, b = x1, fa = f0;
      for (int it = 0; it < 60; ++it) {
        const double m = 0.5 * (a + b), fm = p(m) - level;
        if ((fa < 0) == (fm < 0)) {
          a = m, fa = fm;
        } else {
          b = m;
        }
      }
      roots.push_back(0.5 * (a + b));
    }
    x0 = x1, f0 = f1;
  }
  if (f0 == 0) roots.push_back(x0);
  return roots;
}

bool OnBorder(Point2 p) { return std::abs(p.x) == kBox || std::abs(p.y) == kBox; }

Point2 RandomBorderPoint(Random& random) {
  const double r = UniformReal(random, -kBox, kBox);
  const double side = random.Below(2) ? kBox : -kBox;
  return random.Below(2) ? Point2{side, r} : Point2{r, side};
}

// The keyframe positions of one obstacle (polynomial_fit.get_random_traj_points).
std::vector<Point2> TrajectoryPoints(Random& random, int order) {
  std::vector<Point2> through;
  while (true) {
    through.clear();
    for (int i = 0; i <= order; ++i) {
      through.push_back({static_cast<double>(UniformInt(random, -10, 10)),
                         static_cast<double>(UniformInt(random, -10, 10))});
    }
    bool distinct = true;
    for (size_t i = 0; i < through.size(); ++i) {
      for (size_t j = i + 1; j < through.size(); ++j) distinct &= through[i].x != through[j].x;
    }
    if (distinct) break;
  }
  const Polynomial p(through);
  std::vector<Point2> candidates;
  for (int k = 0; k < 10; ++k) {
    const double x = -kBox + 2 * kBox * k / 9.0;
    candidates.push_back({x, p(x)});
  }
  for (double level : {kBox, -kBox}) {
    for (double x : Crossings(p, level)) candidates.push_back({x, level});
  }
  candidates.push_back({kBox, p(kBox)});
  candidates.push_back({-kBox, p(-kBox)});
  std::vector<Point2> inside;
  for (const Point2& c : candidates) {
    if (std::abs(c.x) > kBox || std::abs(c.y) > kBox) continue;
    const bool seen = std::any_of(inside.begin(), inside.end(),
                                  [&](const Point2& q) { return q.x == c.x && q.y == c.y; });
    if (!seen) inside.push_back(c);
  }
  auto by_x = [](const Point2& a, const Point2& b) { return a.x < b.x; };
  std::stable_sort(inside.begin(), inside.end(), by_x);
  std::vector<Point2> border, normal;
  for (const Point2& q : inside) (OnBorder(q) ? border : normal).push_back(q);
  while (border.size() < 2) border.push_back(RandomBorderPoint(random));
  std::stable_sort(border.begin(), border.end(), by_x);
  std::vector<Point2> points;
  points.push_back(border.front());
  points.insert(points.end(), normal.begin(), normal.end());
  points.push_back(border.back());
  if (random.Below(2)) std::reverse(points.begin(), points.end());
  return points;
}

// The keyframe times (polynomial_fit.calc_time): each segment's speed from the grid
// min_speed + 0.1 k below max_speed, weighted by the normal density around the mean.
ObstacleTrajectory TimedTrajectory(Random& random, const Motion& motion, MotionLaw law) {
  const int order = UniformInt(random, motion.min_order, motion.max_order);
  std::vector<Point2> points = TrajectoryPoints(random, order);
  const double mean = RoundTo(UniformReal(random, motion.min_speed, motion.max_speed), 0.1);
  const double spread = RoundTo(UniformReal(random, motion.min_spread, motion.max_spread), 0.01);
  std::vector<double> speeds, weights;
  for (int k = 0;; ++k) {
    const double speed = motion.min_speed + 0.1 * k;
    if (speed >= motion.max_speed - 1e-9) break;
    speeds.push_back(speed);
    const double z = (speed - mean) / spread;
    weights.push_back(std::exp(-0.5 * z * z));
  }
  double total = 0;
  for (double w : weights) total += w;
  std::vector<double> times{0.0};
  std::vector<Point2> kept{{RoundTo(points.front().x, 0.01), RoundTo(points.front().y, 0.01)}};
  double exact_time = 0;
  for (size_t i = 1; i < points.size(); ++i) {
    double draw = random.Uniform() * total;
    size_t pick = 0;
    while (pick + 1 < weights.size() && draw >= weights[pick]) draw -= weights[pick++];
    const double length = Distance(kept.back(), points[i]);
    exact_time += length / speeds[pick];
    // The plugin source prints keyframes with two decimals (create_plugin_polynomial.py's
    // make_waypoint: "%.2f" for the time and the position), so Gazebo animates rounded ones;
    // a keyframe whose rounded time or position repeats the previous one adds no segment.
    const double time = RoundTo(exact_time, 0.01);
    const Point2 point{RoundTo(points[i].x, 0.01), RoundTo(points[i].y, 0.01)};
    if (time <= times.back() || (point.x == kept.back().x && point.y == kept.back().y)) continue;
    times.push_back(time);
    kept.push_back(point);
  }
  return ObstacleTrajectory(std::move(times), std::move(kept), law);
}

}  // namespace

const char* DynaLevelName(DynaLevel level) {
  switch (level) {
    case DynaLevel::kEasy:
      return "easy";
    case DynaLevel::kMedium:
      return "medium";
    case DynaLevel::kHard:
      return "hard";
  }
  return "?";
}

DynaLevel ParseDynaLevel(const std::string& name) {
  if (name == "easy") return DynaLevel::kEasy;
  if (name == "medium") return DynaLevel::kMedium;
  if (name == "hard") return DynaLevel::kHard;
  throw std::invalid_argument("unknown DynaBARN level '" + name + "' (easy, medium, hard)");
}

std::string DynaWorldId(DynaLevel level, uint64_t seed, int index, MotionLaw law) {
  return std::string("dyna:") + DynaLevelName(level) + ":" + std::to_string(seed) + ":" +
         std::to_string(index) + (law == MotionLaw::kLinear ? ":linear" : "");
}

World GenerateDynaWorld(DynaLevel level, uint64_t seed, int index, MotionLaw law) {
  // Levels get streams of their own: dyna:easy:S and dyna:hard:S are unrelated.
  Random random(
      MixSeed(MixSeed(seed, static_cast<uint64_t>(level) + 1), static_cast<uint64_t>(index)));
  Count count = kLowCount;
  Motion motion = kEasyMotion;
  if (level == DynaLevel::kHard) {
    count = kHighCount, motion = kHardMotion;
  } else if (level == DynaLevel::kMedium) {
    if (random.Below(2)) {
      motion = kHardMotion;
    } else {
      count = kHighCount;
    }
  }
  World world;
  world.id = DynaWorldId(level, seed, index, law);
  // The harness's walls: back_wall 0.5 x 20 m at (-10, 0), top and bottom 20 x 0.5 m at y = +-10.
  for (const auto& [pose, size_x, size_y] :
       {std::tuple{Pose2{-10.0, 0.0}, 0.5, 20.0}, std::tuple{Pose2{0.0, 10.0}, 20.0, 0.5},
        std::tuple{Pose2{0.0, -10.0}, 20.0, 0.5}}) {
    for (const WallSegment& face : BoxFaces(pose, size_x, size_y)) world.walls.push_back(face);
  }
  world.start = kDynaStartPose;
  world.goal = kDynaGoal;
  world.goal_radius = kBarnGoalRadius;
  world.path = MakeReferencePath({}, {world.start.x, world.start.y}, world.goal);
  const int obstacles = UniformInt(random, count.low, count.high);
  for (int i = 0; i < obstacles; ++i)
    world.moving.push_back({kDynaObstacleRadius, TimedTrajectory(random, motion, law)});
  return world;
}

}  // namespace barn
