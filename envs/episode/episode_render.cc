#include "envs/episode/episode_render.h"

#include <cmath>

namespace barn {

namespace {

constexpr Rgb kTrajectoryColor{120, 120, 120};
constexpr Rgb kGlobalPlanColor{40, 160, 40};
constexpr Rgb kBandColor{220, 40, 160};
constexpr Rgb kLaserHitColor{230, 30, 30};
constexpr Rgb kRobotColor{30, 30, 30};
constexpr Rgb kHeadingColor{250, 200, 0};

Point2 RobotToWorld(const Pose2& pose, double x, double y) {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  return {pose.x + c * x - s * y, pose.y + s * x + c * y};
}

}  // namespace

Image EpisodeRenderer::Render(const NavigationEpisode& episode) {
  const World& world = episode.world();
  if (cached_world_id_.empty() || cached_world_id_ != world.id) {
    if (!fixed_view_) view_ = ViewOf(world);
    background_ = RenderWorld(world, view_);
    cached_world_id_ = world.id;
  }
  Image image = background_;
  const double ppm = view_.pixels_per_meter;
  for (size_t i = 0; i < world.moving.size(); ++i) {
    const Point2 p = episode.moving_obstacle_positions()[i];
    image.FillCircle(view_.PixelX(p.x), view_.PixelY(p.y), world.moving[i].radius * ppm,
                     kMovingObstacleColor);
  }
  DrawPolyline(image, view_, episode.trajectory(), 2, kTrajectoryColor);
  DrawPolyline(image, view_, episode.global_plan(), 2, kGlobalPlanColor);
  if (const TimedTrajectory* band = episode.band()) {
    std::vector<Point2> points;
    for (const Pose2& pose : band->poses) points.push_back({pose.x, pose.y});
    DrawPolyline(image, view_, points, 2, kBandColor);
    for (const Point2& p : points)
      image.FillCircle(view_.PixelX(p.x), view_.PixelY(p.y), 2, kBandColor);
  }

  // Laser hits: beams that returned less than the maximum range, from the sensor's pose.
  const Pose2 pose = episode.robot_pose();
  const LaserParams& laser = episode.config().laser;
  const std::vector<float>& scan = episode.scan();
  const Pose2 sensor = laser.SensorPose(pose);
  for (size_t i = 0; i < scan.size(); ++i) {
    if (!(scan[i] < laser.range_max)) continue;
    const double angle =
        pose.yaw + laser.angle_min + static_cast<double>(i) * laser.angle_increment();
    const double x = sensor.x + scan[i] * std::cos(angle), y = sensor.y + scan[i] * std::sin(angle);
    image.FillRect(view_.PixelX(x) - 1, view_.PixelY(y) - 1, view_.PixelX(x) + 1,
                   view_.PixelY(y) + 1, kLaserHitColor);
  }

  // The chassis footprint as a filled rectangle (drawn as thick lines along its length),
  // and a heading tick.
  const JackalParams& robot = episode.config().robot;
  const double half_length = robot.chassis_length / 2, half_width = robot.chassis_width / 2;
  const Point2 back = RobotToWorld(pose, -half_length, 0);
  const Point2 front = RobotToWorld(pose, half_length, 0);
  image.DrawLine(view_.PixelX(back.x), view_.PixelY(back.y), view_.PixelX(front.x),
                 view_.PixelY(front.y), 2 * half_width * ppm, kRobotColor);
  const Point2 nose = RobotToWorld(pose, half_length * 0.9, 0);
  const Point2 centre = RobotToWorld(pose, 0, 0);
  image.DrawLine(view_.PixelX(centre.x), view_.PixelY(centre.y), view_.PixelX(nose.x),
                 view_.PixelY(nose.y), std::max(2.0, 0.05 * ppm), kHeadingColor);
  return image;
}

}  // namespace barn
