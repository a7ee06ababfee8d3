#include "envs/faces/face_observations.h"

#include <algorithm>
#include <cmath>

namespace barn {
namespace {

std::vector<float> ClippedScan(const NavigationEpisode& episode, double laser_clip) {
  const std::vector<float>& scan = episode.scan();
  const float clip = static_cast<float>(laser_clip);
  std::vector<float> clipped(static_cast<size_t>(episode.config().laser.beams), clip);
  for (size_t i = 0; i < std::min(clipped.size(), scan.size()); ++i)
    clipped[i] = std::min(scan[i], clip);
  return clipped;
}

}  // namespace

Pose2 RelativeTo(const Pose2& origin, const Pose2& pose) {
  const double c = std::cos(origin.yaw), s = std::sin(origin.yaw);
  const double dx = pose.x - origin.x, dy = pose.y - origin.y;
  return {c * dx + s * dy, -s * dx + c * dy, WrapAngle(pose.yaw - origin.yaw)};
}

TrackingWindow StartTrackingWindow(const NavigationEpisode& episode, int steps,
                                   double step_seconds) {
  TrackingWindow window;
  // The band lives in the frame the stack plans in (the localisation estimate's): the
  // window's poses are taken there too, so that drift of the estimate does not show up
  // as tracking error (the episode's own tracking error is measured the same way).
  window.start_pose = episode.estimated_pose();
  window.start_true_pose = episode.robot_pose();
  window.start_time = episode.time();
  const TimedTrajectory* band = episode.band();
  window.active = band != nullptr;
  const double since_plan = episode.time() - episode.plan_time();
  for (int j = 1; j <= steps; ++j) {
    const Pose2 target = band ? band->PoseAtTime(since_plan + j * step_seconds) : window.start_pose;
    window.waypoints.push_back(RelativeTo(window.start_pose, target));
  }
  return window;
}

int TrackingWindowStep(const TrackingWindow& window, const NavigationEpisode& episode, int steps,
                       double step_seconds) {
  const long step = std::lround((episode.time() - window.start_time) / step_seconds);
  return static_cast<int>(std::clamp(step, 0L, static_cast<long>(steps - 1)));
}

double TrackingWindowError(const TrackingWindow& window, const NavigationEpisode& episode,
                           int index, bool true_pose) {
  const Pose2 pose = true_pose ? RelativeTo(window.start_true_pose, episode.robot_pose())
                               : RelativeTo(window.start_pose, episode.estimated_pose());
  const Pose2& target = window.waypoints.at(static_cast<size_t>(index));
  return std::hypot(pose.x - target.x, pose.y - target.y);
}

ArraySpec ScanObservationSpec(double clip_m) {
  return {"obs:scan", DType::kFloat32,        {LaserParams{}.beams}, 0.0, clip_m,
          "m",        "laser ranges, clipped"};
}

std::map<std::string, std::vector<float>> CompensationObservation(const NavigationEpisode& episode,
                                                                  const TrackingWindow& window,
                                                                  double laser_clip) {
  std::map<std::string, std::vector<float>> obs;
  obs["obs:scan"] = ClippedScan(episode, laser_clip);
  std::vector<float>& waypoints = obs["obs:waypoints"];
  for (const Pose2& w : window.waypoints) {
    waypoints.push_back(static_cast<float>(w.x));
    waypoints.push_back(static_cast<float>(w.y));
    waypoints.push_back(static_cast<float>(w.yaw));
  }
  obs["obs:step"] = {static_cast<float>(window.step)};
  const Pose2 pose = RelativeTo(window.start_pose, episode.estimated_pose());
  obs["obs:pose"] = {static_cast<float>(pose.x), static_cast<float>(pose.y),
                     static_cast<float>(pose.yaw)};
  const BodyTwist twist = episode.robot_twist();
  obs["obs:velocity"] = {static_cast<float>(twist.forward), static_cast<float>(twist.yaw_rate)};
  double v = 0, w = 0;
  if (const TimedTrajectory* band = episode.band())
    SampleTrajectoryVelocity(*band, episode.time() - episode.plan_time(), &v, &w);
  obs["obs:feedforward"] = {static_cast<float>(v), static_cast<float>(w)};
  return obs;
}

std::map<std::string, std::vector<float>> TuningObservation(const NavigationEpisode& episode,
                                                            const std::vector<std::string>& observe,
                                                            const TuningAction& action,
                                                            double laser_clip) {
  std::map<std::string, std::vector<float>> obs;
  obs["obs:scan"] = ClippedScan(episode, laser_clip);
  const Pose2 pose = episode.robot_pose();
  for (const std::string& key : observe) {
    if (key == "goal") {
      const Point2 goal = episode.world().goal;
      const double bearing = WrapAngle(std::atan2(goal.y - pose.y, goal.x - pose.x) - pose.yaw);
      obs["obs:goal"] = {static_cast<float>(std::hypot(goal.x - pose.x, goal.y - pose.y)),
                         static_cast<float>(bearing)};
    } else if (key == "velocity") {
      const BodyTwist twist = episode.robot_twist();
      obs["obs:velocity"] = {static_cast<float>(twist.forward), static_cast<float>(twist.yaw_rate)};
    } else if (key == "params") {
      std::vector<float>& normalised = obs["obs:params"];
      for (size_t i = 0; i < action.params.size(); ++i) {
        const double value = episode.GetParameter(action.params[i]);
        const double span = action.high[i] - action.low[i];
        normalised.push_back(
            static_cast<float>(std::clamp(2.0 * (value - action.low[i]) / span - 1.0, -1.0, 1.0)));
      }
    } else if (key == "stuck_for") {
      obs["obs:stuck_for"] = {static_cast<float>(episode.infeasible_for())};
    } else if (key == "time") {
      obs["obs:time"] = {static_cast<float>(episode.clock_time())};
    }
  }
  return obs;
}

}  // namespace barn
