#include "sim/physics.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace mbl {
namespace {

constexpr double kScale = 10;      // Box2D length units per metre
constexpr double kGravity = 9.81;  // m/s^2, for ground and wheel friction

b2Vec2 ToB2(Vec2 p) { return {static_cast<float>(p.x * kScale), static_cast<float>(p.y * kScale)}; }
float ToB2(double length) { return static_cast<float>(length * kScale); }

// Fixture user data: which body a fixture belongs to.
constexpr uintptr_t kRobotTag = 1, kWallTag = 2, kObjectTag0 = 3;

}  // namespace

struct Simulation::Box2d : b2ContactListener {
  explicit Box2d(Simulation& sim) : sim_(sim), world(b2Vec2(0, 0)) { world.SetContactListener(this); }

  void BeginContact(b2Contact* c) override { Touch(c, +1); }
  void EndContact(b2Contact* c) override { Touch(c, -1); }

  void Touch(b2Contact* c, int delta) {
    uintptr_t a = c->GetFixtureA()->GetUserData().pointer;
    uintptr_t b = c->GetFixtureB()->GetUserData().pointer;
    if (b == kRobotTag) std::swap(a, b);
    if (a != kRobotTag) return;
    int& count = b == kWallTag ? wall_contacts : object_contacts[b - kObjectTag0];
    if (delta > 0 && count == 0) ++(b == kWallTag ? sim_.collisions_.walls : sim_.collisions_.objects);
    count += delta;
  }

  Simulation& sim_;
  b2World world;
  b2Body* robot = nullptr;
  std::vector<b2Body*> objects;
  std::vector<b2FrictionJoint*> ground;              // per object: its friction with the floor (nullptr: a post)
  std::vector<std::array<double, 2>> ground_limits;  // per object: mu m g and its torque limit (Box2D units)
  int wall_contacts = 0;                             // robot-wall contacts touching now
  std::vector<int> object_contacts;                  // robot-object contacts touching now, per object
};

Simulation::Simulation(const WorldModel& model, uint64_t seed, const PhysicsOptions& options,
                       std::optional<Pose2> start)
    : Simulation(model, std::make_unique<mbl::Rng>(seed), options, start) {}

Simulation::Simulation(const WorldModel& model, mbl::Rng& rng, const PhysicsOptions& options,
                       std::optional<Pose2> start)
    : Simulation(model, std::unique_ptr<mbl::Rng>(), options, start, &rng) {}

Simulation::Simulation(const WorldModel& model, std::unique_ptr<mbl::Rng> own, const PhysicsOptions& options,
                       std::optional<Pose2> start, mbl::Rng* rng)
    : model_(model),
      options_(options),
      caster_(model.walls),
      objects_(model.objects),
      own_rng_(std::move(own)),
      rng_(rng ? rng : own_rng_.get()),
      b2_(std::make_unique<Box2d>(*this)) {
  b2World& world = b2_->world;
  // At most a few mm per step against walls of at least 2 mm (and a 93 mm disc): discrete
  // collision cannot tunnel, and time-of-impact sub-stepping would only cost time.
  world.SetContinuousPhysics(false);

  b2BodyDef wall_def;
  b2Body* walls = world.CreateBody(&wall_def);
  for (const Wall& w : model_.walls) {
    const Rect r = WallRect(w);
    b2PolygonShape shape;
    shape.SetAsBox(ToB2(r.half_length), ToB2(r.half_width), ToB2(r.centre),
                   static_cast<float>(std::atan2(r.axis.y, r.axis.x)));
    b2FixtureDef fd;
    fd.shape = &shape;
    fd.friction = static_cast<float>(options_.body_friction);
    fd.userData.pointer = kWallTag;
    walls->CreateFixture(&fd);
  }

  b2BodyDef ground_def;  // the floor that friction joints hold objects to
  b2Body* ground = world.CreateBody(&ground_def);
  b2_->object_contacts.assign(objects_.size(), 0);
  for (size_t k = 0; k < objects_.size(); ++k) {
    const WorldObject& o = objects_[k];
    b2BodyDef bd;
    bd.type = o.kind == ObjectKind::kPost ? b2_staticBody : b2_dynamicBody;  // posts stand fixed
    bd.position = ToB2(o.pose.Position());
    bd.angle = static_cast<float>(o.pose.theta);
    b2Body* body = world.CreateBody(&bd);
    b2CircleShape circle;
    b2PolygonShape square;
    double area = 0;
    b2FixtureDef fd;
    if (IsRound(o.kind)) {
      circle.m_radius = ToB2(o.radius);
      fd.shape = &circle;
      area = kPi * o.radius * o.radius;
    } else {
      square.SetAsBox(ToB2(o.radius), ToB2(o.radius));
      fd.shape = &square;
      area = 4 * o.radius * o.radius;
    }
    fd.density = static_cast<float>(o.mass / (area * kScale * kScale));
    fd.friction = static_cast<float>(options_.body_friction);
    fd.userData.pointer = kObjectTag0 + k;
    body->CreateFixture(&fd);
    b2_->objects.push_back(body);
    if (o.kind == ObjectKind::kPost) {
      b2_->ground.push_back(nullptr);
      b2_->ground_limits.push_back({0, 0});
      continue;
    }
    b2FrictionJointDef jd;
    jd.Initialize(ground, body, body->GetWorldCenter());
    const double force = o.friction * o.mass * kGravity;
    b2_->ground_limits.push_back({force * kScale, force * (2.0 / 3.0) * o.radius * kScale * kScale});
    jd.maxForce = static_cast<float>(b2_->ground_limits.back()[0]);
    jd.maxTorque = static_cast<float>(b2_->ground_limits.back()[1]);
    b2_->ground.push_back(static_cast<b2FrictionJoint*>(world.CreateJoint(&jd)));
  }

  const RobotSpec& spec = model_.robot;
  const Pose2 p = start.value_or(model_.start);
  b2BodyDef bd;
  bd.type = b2_dynamicBody;
  bd.position = ToB2(p.Position());
  bd.angle = static_cast<float>(p.theta);
  bd.allowSleep = false;
  b2_->robot = world.CreateBody(&bd);
  b2CircleShape disc;
  disc.m_radius = ToB2(0.5 * spec.diameter);
  b2FixtureDef fd;
  fd.shape = &disc;
  fd.density = static_cast<float>(spec.mass / (kPi * 0.25 * spec.diameter * spec.diameter * kScale * kScale));
  fd.friction = static_cast<float>(options_.body_friction);
  fd.userData.pointer = kRobotTag;
  b2_->robot->CreateFixture(&fd);
}

Simulation::~Simulation() = default;

void Simulation::SetDrive(double v, double omega) {
  cmd_v_ = v;
  cmd_w_ = omega;
}

void Simulation::Step() {
  const RobotSpec& spec = model_.robot;
  const double dt = options_.step;
  // Commanded motion within the speed, turn and wheel-rate limits.
  double v = std::clamp(cmd_v_, -spec.max_speed, spec.max_speed);
  double w = std::clamp(cmd_w_, -spec.max_turn, spec.max_turn);
  const double half_base = 0.5 * spec.wheel.base;
  const double wheel_max = spec.wheel.max_rate * 0.5 * spec.wheel.diameter;
  const double over = std::max(std::abs(v - w * half_base), std::abs(v + w * half_base)) / wheel_max;
  if (over > 1) {
    v /= over;
    w /= over;
  }
  // Real motors: a first-order lag behind the command, and a deadband each wheel must exceed.
  const WheelNoise& wn = options_.wheels;
  if (wn.motor_lag > 0) {
    const double a = 1 - std::exp(-dt / wn.motor_lag);
    lag_v_ += a * (v - lag_v_);
    lag_w_ += a * (w - lag_w_);
    v = lag_v_;
    w = lag_w_;
  }
  if (wn.deadband > 0) {
    double l = v - w * half_base, r = v + w * half_base;
    if (std::abs(l) < wn.deadband) l = 0;
    if (std::abs(r) < wn.deadband) r = 0;
    v = 0.5 * (l + r);
    w = (r - l) / (2 * half_base);
  }
  // The motor set-point follows within the acceleration limits.
  set_v_ += std::clamp(v - set_v_, -spec.max_accel * dt, spec.max_accel * dt);
  set_w_ += std::clamp(w - set_w_, -spec.max_turn_accel * dt, spec.max_turn_accel * dt);

  // Wheels push the body towards the set-point, within traction.
  b2Body* body = b2_->robot;
  const double m = body->GetMass();
  const double inertia = body->GetInertia() / (kScale * kScale);  // kg m^2
  const Pose2 before = RobotPose();
  const Vec2 fwd{std::cos(before.theta), std::sin(before.theta)}, side{-fwd.y, fwd.x};
  Vec2 vel = free_velocity_;
  double turn_rate = free_turn_;
  if (!free_) {
    const b2Vec2 bv = body->GetLinearVelocity();
    vel = {bv.x / kScale, bv.y / kScale};
    turn_rate = body->GetAngularVelocity();
  }
  Vec2 impulse = m * ((set_v_ - Dot(vel, fwd)) * fwd + (-Dot(vel, side)) * side);
  const double traction = options_.wheel_grip * m * kGravity * dt;
  if (const double n = std::sqrt(Dot(impulse, impulse)); n > traction) impulse = (traction / n) * impulse;
  const double turn_impulse = std::clamp(inertia * (set_w_ - turn_rate), -traction * half_base, traction * half_base);

  if (free_steps_ == 0) free_steps_ = FreeFlightSteps();
  if (free_steps_ > 0) {  // nothing within reach: the free disc's motion, as Box2D integrates it
    --free_steps_;
    free_velocity_ = vel + (1 / m) * impulse;
    free_turn_ = turn_rate + turn_impulse / inertia;
    free_pose_ = {before.x + dt * free_velocity_.x, before.y + dt * free_velocity_.y, before.theta + dt * free_turn_};
    free_ = true;
  } else {
    if (free_) {  // hand the state back to Box2D
      body->SetTransform(ToB2(free_pose_.Position()), static_cast<float>(free_pose_.theta));
      body->SetLinearVelocity(ToB2(free_velocity_));
      body->SetAngularVelocity(static_cast<float>(free_turn_));
      free_ = false;
    }
    body->ApplyLinearImpulseToCenter(ToB2(impulse), true);
    body->ApplyAngularImpulse(static_cast<float>(turn_impulse * kScale * kScale), true);
    SetGroundFriction();
    b2_->world.Step(static_cast<float>(dt), options_.velocity_iterations, options_.position_iterations);
    ++box2d_steps_;
  }
  ++steps_;

  // Encoders: the wheels roll with the body's actual motion, on the true wheel base; they count
  // turns of wheels whose true diameters differ from the nominal one the odometry assumes, and
  // spin a little more than the body moves while they accelerate.
  const Pose2 after = RobotPose();
  const double turn = after.theta - before.theta;
  const double mid = before.theta + 0.5 * turn;
  const double ds = (after.x - before.x) * std::cos(mid) + (after.y - before.y) * std::sin(mid);
  const double true_half_base = half_base * (1 + wn.base_error);
  double left = ds - turn * true_half_base, right = ds + turn * true_half_base;
  // Held back by a wall or a heavy object, the wheels turn on towards their set-point and spin
  // on the floor: the encoders count part of the travel the body did not make.
  if (wn.stall_spin > 0 && !free_ && Touching()) {
    const double set_left = (set_v_ - set_w_ * half_base) * dt, set_right = (set_v_ + set_w_ * half_base) * dt;
    left += wn.stall_spin * (set_left - left);
    right += wn.stall_spin * (set_right - right);
  }
  if (wn.slip > 0) {
    const double rate_left = left / dt, rate_right = right / dt;
    constexpr double kMaxSlip = 0.2;  // a bump's spike of acceleration spins the wheels, within reason
    left *= 1 + std::min(kMaxSlip, wn.slip * std::abs(rate_left - rate_left_) / dt);
    right *= 1 + std::min(kMaxSlip, wn.slip * std::abs(rate_right - rate_right_) / dt);
    rate_left_ = rate_left;
    rate_right_ = rate_right;
  }
  if (wn.diameter_error != 0) {
    left /= 1 + wn.diameter_error;
    right /= 1 - wn.diameter_error;
  }
  if (wn.encoder_noise > 0) {
    left *= 1 + wn.encoder_noise * Gaussian(*rng_);
    right *= 1 + wn.encoder_noise * Gaussian(*rng_);
  }
  const double wheel_radius = 0.5 * spec.wheel.diameter;
  wheel_left_ += left / wheel_radius;
  wheel_right_ += right / wheel_radius;

  for (size_t k = 0; k < objects_.size(); ++k) {
    const b2Body* ob = b2_->objects[k];
    if (!ob->IsAwake()) continue;
    const b2Vec2 p = ob->GetPosition();
    objects_[k].pose = {p.x / kScale, p.y / kScale, ob->GetAngle()};
  }
}

void Simulation::SetGroundFriction() {
  // The floor's friction on a sliding object is one wrench (force, torque) opposing its motion
  // (v, omega), on an ellipse of limits F = mu m g and T = (2/3) r F (Howe and Cutkosky's
  // ellipsoidal limit surface; c = T / F): F v / k and T c |omega| / k, k = |(v, c omega)|. A
  // friction joint caps force and torque each on their own: a box pushed off its centre by less
  // than c would slide without turning. So the caps follow the last step's motion; at rest
  // both hold in full (static friction).
  for (size_t k = 0; k < b2_->objects.size(); ++k) {
    b2FrictionJoint* joint = b2_->ground[k];
    const b2Body* body = b2_->objects[k];
    if (!joint || !body->IsAwake()) continue;
    const auto [force, torque] = b2_->ground_limits[k];
    if (!(force > 0)) continue;  // (a frictionless floor: nothing to share out)
    const double c = torque / force;
    const double v = body->GetLinearVelocity().Length(), w = c * std::abs(body->GetAngularVelocity());
    const double norm = std::hypot(v, w);
    constexpr double kRest = 1e-4;  // Box2D units per second: a tenth of a millimetre a second
    joint->SetMaxForce(static_cast<float>(norm < kRest ? force : force * v / norm));
    joint->SetMaxTorque(static_cast<float>(norm < kRest ? torque : torque * w / norm));
  }
}

bool Simulation::Touching() const {
  return b2_->wall_contacts > 0 ||
         std::any_of(b2_->object_contacts.begin(), b2_->object_contacts.end(), [](int n) { return n > 0; });
}

int64_t Simulation::FreeFlightSteps() const {
  if (b2_->wall_contacts > 0) return 0;
  for (size_t k = 0; k < objects_.size(); ++k)
    if (b2_->object_contacts[k] > 0 || b2_->objects[k]->IsAwake()) return 0;
  // Each step moves the disc at most v_max dt; Box2D starts touching within its 1 mm skin.
  constexpr int64_t kMaxSteps = 100;
  constexpr double kMargin = 0.003;  // m
  const double speed = std::max(
      model_.robot.max_speed, free_ ? std::sqrt(Dot(free_velocity_, free_velocity_)) : [&] {
        const b2Vec2 v = b2_->robot->GetLinearVelocity();
        return std::sqrt(v.x * v.x + v.y * v.y) / kScale;
      }());
  const double reach = speed * options_.step;
  const double radius = 0.5 * model_.robot.diameter + kMargin;
  const double clearance = caster_.Clearance(RobotPose().Position(), radius + kMaxSteps * reach, objects_) - radius;
  if (clearance <= 0) return 0;
  return reach <= 0 ? kMaxSteps : std::min(kMaxSteps, static_cast<int64_t>(clearance / reach));
}

Pose2 Simulation::RobotPose() const {
  if (free_) return free_pose_;
  const b2Vec2 p = b2_->robot->GetPosition();
  return {p.x / kScale, p.y / kScale, b2_->robot->GetAngle()};
}

double Simulation::RobotSpeed() const {
  if (free_) return free_velocity_.x * std::cos(free_pose_.theta) + free_velocity_.y * std::sin(free_pose_.theta);
  const b2Vec2 v = b2_->robot->GetLinearVelocity();
  const double a = b2_->robot->GetAngle();
  return (v.x * std::cos(a) + v.y * std::sin(a)) / kScale;
}

double Simulation::RobotTurnRate() const { return free_ ? free_turn_ : b2_->robot->GetAngularVelocity(); }

namespace {
int64_t Ticks(double wheel_angle, int ticks_per_rev) {
  return static_cast<int64_t>(std::floor(wheel_angle / (2 * kPi) * ticks_per_rev));
}
}  // namespace

int64_t Simulation::TicksLeft() const { return Ticks(wheel_left_, model_.robot.wheel.ticks_per_rev); }
int64_t Simulation::TicksRight() const { return Ticks(wheel_right_, model_.robot.wheel.ticks_per_rev); }

}  // namespace mbl
