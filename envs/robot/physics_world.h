// The rigid-body world of one episode (Box2D 2.4, top-down, no gravity): the world's
// cylinders and walls as static shapes, its moving cylinders as kinematic bodies on their
// trajectories (they push nothing and nothing pushes them), the Jackal as a dynamic body
// moved by the drive model, and every contact of the robot with anything recorded as a
// collision.
#pragma once

#include <memory>
#include <vector>

#include "common/body_twist.h"
#include "envs/robot/drive_model.h"
#include "envs/robot/robot_params.h"
#include "worlds/world.h"

class b2World;
class b2Body;

namespace barn {

struct CollisionEvent {
  double time = 0;  // s, simulated time at the end of the step in which contact began
  Point2 point;     // m, world frame contact point
};

class PhysicsWorld {
 public:
  // The robot starts at rest at `start`; the moving obstacles stand where their loops are at
  // `obstacle_time_origin` (s), the loop time of the episode's start. Throws
  // std::invalid_argument on bad parameters.
  PhysicsWorld(const World& world, const JackalParams& params, Pose2 start,
               double obstacle_time_origin = 0.0);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  // A velocity command received now (m/s, rad/s); it holds until the next one or until
  // the controller's command timeout.
  void SetCommand(double linear, double angular);
  // One fixed physics step of params.physics_step seconds.
  void Step();
  // Steps until `seconds` more of simulated time have passed (rounded to whole steps).
  void Advance(double seconds);

  double time() const { return time_; }  // s
  long steps() const { return steps_; }
  Pose2 robot_pose() const;
  BodyTwist robot_twist() const;
  const JackalParams& params() const { return params_; }
  // The wheel surface speeds the controller drives (the wheel encoders' view), m/s.
  double left_wheel_speed() const { return drive_.left_wheel_speed(); }
  double right_wheel_speed() const { return drive_.right_wheel_speed(); }
  const std::vector<CollisionEvent>& collisions() const { return collisions_; }
  // Where the moving obstacles are now, in the world's order (empty in a static world).
  const std::vector<Point2>& moving_obstacle_positions() const { return moving_positions_; }
  // Their loops' time now: the origin plus the simulated time (s).
  double obstacle_time() const { return obstacle_time_origin_ + time_; }
  bool collided() const { return !collisions_.empty(); }

 private:
  class ContactRecorder;
  // The moving obstacles at the current time, with the velocity that takes each to where it
  // is one step later (none across the jump at the end of a loop).
  void PlaceMovingObstacles();

  JackalParams params_;
  Point2 center_of_mass_;  // m, base frame (params_.CenterOfMass(), read every twist)
  DriveModel drive_;
  std::unique_ptr<b2World> world_;
  std::unique_ptr<ContactRecorder> recorder_;
  b2Body* robot_ = nullptr;
  std::vector<ObstacleTrajectory> trajectories_;  // of the moving obstacles
  std::vector<b2Body*> moving_;                   // their kinematic bodies
  std::vector<Point2> moving_positions_;
  double obstacle_time_origin_ = 0;  // s
  double time_ = 0;
  long steps_ = 0;
  std::vector<CollisionEvent> collisions_;
};

}  // namespace barn
