#include "envs/robot/physics_world.h"

#include <box2d/box2d.h>

#include <cmath>
#include <stdexcept>

namespace barn {
namespace {

// Box2D keeps a skin of b2_polygonRadius around polygons and reports contact at the skin;
// shrinking the boxes by it makes contact begin at the true footprint.
constexpr double kSkin = b2_polygonRadius;  // m

void AddBox(b2Body* body, double center_x, double center_y, double half_x, double half_y) {
  b2PolygonShape box;
  box.SetAsBox(static_cast<float>(half_x - kSkin), static_cast<float>(half_y - kSkin),
               b2Vec2(static_cast<float>(center_x), static_cast<float>(center_y)), 0.0f);
  b2FixtureDef fixture;
  fixture.shape = &box;
  fixture.density = 1.0f;   // mass data is overridden below
  fixture.friction = 0.0f;  // contact is a collision: no sliding along obstacles matters
  body->CreateFixture(&fixture);
}

}  // namespace

// Records the first touching point of every robot contact; static-static pairs never arise.
class PhysicsWorld::ContactRecorder : public b2ContactListener {
 public:
  explicit ContactRecorder(PhysicsWorld* owner) : owner_(owner) {}
  void BeginContact(b2Contact* contact) override {
    if (!contact->IsTouching()) return;
    b2WorldManifold manifold;
    contact->GetWorldManifold(&manifold);
    const int points = contact->GetManifold()->pointCount;
    Point2 point{0, 0};
    for (int i = 0; i < points; ++i) {
      point.x += manifold.points[i].x / points;
      point.y += manifold.points[i].y / points;
    }
    owner_->collisions_.push_back({owner_->time_ + owner_->params_.physics_step, point});
  }

 private:
  PhysicsWorld* owner_;
};

PhysicsWorld::PhysicsWorld(const World& world, const JackalParams& params, Pose2 start,
                           double obstacle_time_origin)
    : params_(params),
      center_of_mass_(params.CenterOfMass()),
      drive_(params),
      obstacle_time_origin_(obstacle_time_origin) {
  world_ = std::make_unique<b2World>(b2Vec2(0.0f, 0.0f));
  recorder_ = std::make_unique<ContactRecorder>(this);
  world_->SetContactListener(recorder_.get());

  b2BodyDef ground_def;
  b2Body* ground = world_->CreateBody(&ground_def);
  for (const Cylinder& cylinder : world.cylinders) {
    b2CircleShape circle;
    circle.m_p.Set(static_cast<float>(cylinder.center.x), static_cast<float>(cylinder.center.y));
    circle.m_radius = static_cast<float>(cylinder.radius);
    ground->CreateFixture(&circle, 0.0f);
  }
  for (const WallSegment& wall : world.walls) {
    b2EdgeShape edge;
    edge.SetTwoSided(b2Vec2(static_cast<float>(wall.a.x), static_cast<float>(wall.a.y)),
                     b2Vec2(static_cast<float>(wall.b.x), static_cast<float>(wall.b.y)));
    ground->CreateFixture(&edge, 0.0f);
  }

  for (const MovingObstacle& obstacle : world.moving) {
    b2BodyDef body_def;
    body_def.type = b2_kinematicBody;
    body_def.allowSleep = false;
    b2Body* body = world_->CreateBody(&body_def);
    b2CircleShape circle;
    circle.m_radius = static_cast<float>(obstacle.radius);
    body->CreateFixture(&circle, 0.0f);
    trajectories_.push_back(obstacle.trajectory);
    moving_.push_back(body);
  }
  PlaceMovingObstacles();

  b2BodyDef robot_def;
  robot_def.type = b2_dynamicBody;
  robot_def.position.Set(static_cast<float>(start.x), static_cast<float>(start.y));
  robot_def.angle = static_cast<float>(start.yaw);
  robot_def.allowSleep = false;
  robot_def.bullet = true;  // continuous collision against static shapes at speed
  robot_ = world_->CreateBody(&robot_def);
  // Footprint: the chassis box and the four wheels, which stick out beyond it.
  AddBox(robot_, 0, 0, params_.chassis_length / 2, params_.chassis_width / 2);
  for (double x : {params_.wheelbase / 2, -params_.wheelbase / 2}) {
    for (double y : {params_.track / 2, -params_.track / 2}) {
      AddBox(robot_, x, y, params_.wheel_radius, params_.wheel_width / 2);
    }
  }
  b2MassData mass;
  mass.mass = static_cast<float>(params_.Mass());
  const Point2 com = center_of_mass_;
  mass.center.Set(static_cast<float>(com.x), static_cast<float>(com.y));
  // Box2D takes the inertia about the body origin.
  mass.I =
      static_cast<float>(params_.YawInertia() + params_.Mass() * (com.x * com.x + com.y * com.y));
  robot_->SetMassData(&mass);
}

PhysicsWorld::~PhysicsWorld() = default;

void PhysicsWorld::SetCommand(double linear, double angular) {
  drive_.SetCommand(linear, angular, time_);
}

void PhysicsWorld::Step() {
  const double dt = params_.physics_step;
  const b2Vec2 linear = robot_->GetLinearVelocity();
  PlanarBodyVelocity velocity{linear.x, linear.y, robot_->GetAngularVelocity()};
  drive_.Step(time_ + dt, dt, robot_->GetAngle(), velocity);
  robot_->SetLinearVelocity(
      b2Vec2(static_cast<float>(velocity.vx), static_cast<float>(velocity.vy)));
  robot_->SetAngularVelocity(static_cast<float>(velocity.omega));
  world_->Step(static_cast<float>(dt), 8, 3);
  ++steps_;
  // The time is a step count times the step, so it never drifts by accumulated rounding.
  time_ = static_cast<double>(steps_) * dt;
  if (!moving_.empty()) PlaceMovingObstacles();
}

void PhysicsWorld::PlaceMovingObstacles() {
  const double dt = params_.physics_step, t = obstacle_time();
  moving_positions_.resize(moving_.size());
  for (size_t i = 0; i < moving_.size(); ++i) {
    const ObstacleTrajectory& trajectory = trajectories_[i];
    const Point2 now = trajectory.At(t), next = trajectory.At(t + dt);
    // Across the end of its loop an obstacle jumps back to its start: no velocity then.
    const bool wraps =
        std::floor((t + dt) / trajectory.period()) != std::floor(t / trajectory.period());
    moving_[i]->SetTransform(b2Vec2(static_cast<float>(now.x), static_cast<float>(now.y)), 0.0f);
    moving_[i]->SetLinearVelocity(wraps ? b2Vec2(0.0f, 0.0f)
                                        : b2Vec2(static_cast<float>((next.x - now.x) / dt),
                                                 static_cast<float>((next.y - now.y) / dt)));
    moving_positions_[i] = now;
  }
}

void PhysicsWorld::Advance(double seconds) {
  const long count = std::lround(seconds / params_.physics_step);
  for (long i = 0; i < count; ++i) Step();
}

Pose2 PhysicsWorld::robot_pose() const {
  const b2Vec2 p = robot_->GetPosition();
  return {p.x, p.y, WrapAngle(robot_->GetAngle())};
}

BodyTwist PhysicsWorld::robot_twist() const {
  const b2Vec2 v = robot_->GetLinearVelocity();  // of the centre of mass
  const double yaw = robot_->GetAngle();
  const double omega = robot_->GetAngularVelocity();
  const double c = std::cos(yaw), s = std::sin(yaw);
  // The base origin's velocity: the centre of mass's minus omega x (centre of mass - origin).
  BodyTwist twist{c * v.x + s * v.y, -s * v.x + c * v.y, omega};
  const Point2 com = center_of_mass_;
  if (com.x != 0 || com.y != 0) {  // (no -0.0 + 0.0 for a centred mass)
    twist.forward += omega * com.y;
    twist.lateral -= omega * com.x;
  }
  return twist;
}

}  // namespace barn
