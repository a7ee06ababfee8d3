// The observations of the two faces as free functions of a navigation episode, so that a
// face and a frozen policy standing in for it (rc50 under the tuning face, a frozen tuner
// above the compensation face) see exactly the same inputs.
#pragma once

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "envs/episode/navigation_episode.h"
#include "envs/faces/env_spec.h"
#include "envs/faces/tuning_action.h"

namespace barn {

// `pose` in the frame of `origin`.
Pose2 RelativeTo(const Pose2& origin, const Pose2& pose);

// One 0.1 s tracking window of the compensation layer. A window starts at every planning
// cycle (the planner's tick) and spans `steps` controller periods, under the compensation
// face (one window = one of its episodes) and a frozen compensator alike. A window that
// starts without a valid trajectory is inactive: the stack commands a stop, and the
// feedback is withheld for the whole window (the face skips such windows).
struct TrackingWindow {
  Pose2 start_pose;       // the estimated pose (the planning frame's) at the window's start
  Pose2 start_true_pose;  // the true pose then (for the true-pose tracking error)
  std::vector<Pose2>
      waypoints;          // band poses at (j + 1) * step_seconds after now, in the start frame
  double start_time = 0;  // s
  int step = 0;
  bool active = false;  // a valid trajectory at the start
};
TrackingWindow StartTrackingWindow(const NavigationEpisode& episode, int steps,
                                   double step_seconds);
// The window's step at the episode's current time: whole controller periods since its start,
// at most steps - 1.
int TrackingWindowStep(const TrackingWindow& window, const NavigationEpisode& episode, int steps,
                       double step_seconds);
// The distance (m) of the robot from waypoint `index`: in the planning frame (the estimate,
// `true_pose` false) or with the true poses (the waypoint carried onto the true start pose).
double TrackingWindowError(const TrackingWindow& window, const NavigationEpisode& episode,
                           int index, bool true_pose);

// Both faces' "obs:scan": the laser's ranges (one per beam of BARN's laser, LaserParams),
// clipped to [0, clip_m] m.
ArraySpec ScanObservationSpec(double clip_m);

// The compensation face's observation keys and values ("obs:scan", "obs:waypoints", ...).
std::map<std::string, std::vector<float>> CompensationObservation(const NavigationEpisode& episode,
                                                                  const TrackingWindow& window,
                                                                  double laser_clip);

// "obs:scan" plus the optional keys in `observe` ("goal", "velocity", "params", "stuck_for",
// "time").
std::map<std::string, std::vector<float>> TuningObservation(const NavigationEpisode& episode,
                                                            const std::vector<std::string>& observe,
                                                            const TuningAction& action,
                                                            double laser_clip);

}  // namespace barn
