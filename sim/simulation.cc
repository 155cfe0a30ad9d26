#include "sim/simulation.h"

#include <LinearMath/btAabbUtil2.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "core/error.h"
#include "core/random.h"
#include "core/units.h"
#include "sim/contact_episodes.h"
#include "sim/controller.h"
#include "sim/drivetrain.h"
#include "sim/light_sensor.h"

static_assert(sizeof(btScalar) == sizeof(double), "crashlab needs Bullet's double-precision build");

namespace crashlab::sim {
namespace {

constexpr double kWallThicknessM = 0.02;
constexpr double kWallHeightM = 0.10;
// Collision margin of the chassis boxes. Bullet rounds box corners by the
// margin; 1 mm keeps the footprint a sharp rectangle at the scale of a robot.
constexpr double kChassisMarginM = 0.001;
// Below this closing speed an impact gets no restitution (Bullet's default,
// 0.2 m/s, is as fast as the robots themselves drive).
constexpr double kRestitutionThresholdMps = 1e-3;
// Contacts separated by less than this belong to one episode: vehicles that
// push each other chatter in and out of contact from step to step.
constexpr double kEpisodeGapS = 0.05;
// A collision pulse ends after this long without an impulsive contact force.
// A body the first strike set rotating strikes again within a few ms (the
// bundled T-bone: 0.080 N s, then 0.062 N s 6 ms later, the struck robot's
// rear swinging into the striker); robots whose motors drive them back into
// contact take longer (dark-crossing: 0.154 N s, apart for 18 ms, then a
// push), and that is pushing, not the collision.
constexpr double kPulseGapS = 0.010;

// User index of a collision object: a vehicle's index (>= 0) or -1 - wall index.
int WallUserIndex(int wall) { return -1 - wall; }

// Pairwise materials. Bullet combines per-object coefficients (product by
// default); crashlab's scenario gives them per pair instead, so every object
// points at this table and the combiner looks the pair up.
struct PairMaterials {
  double vehicle_restitution = 0.0;
  double vehicle_friction = 0.0;
  double wall_restitution = 0.0;
  double wall_friction = 0.0;
};

const PairMaterials& MaterialsOf(const btCollisionObject* a) {
  return *static_cast<const PairMaterials*>(a->getUserPointer());
}

bool IsWallPair(const btCollisionObject* a, const btCollisionObject* b) {
  return a->getUserIndex() < 0 || b->getUserIndex() < 0;
}

// Objects that are not crashlab's (no materials table) combine as Bullet does
// by default, so other Bullet worlds in the same process behave as usual.
btScalar CombinedRestitution(const btCollisionObject* a, const btCollisionObject* b) {
  if (a->getUserPointer() == nullptr || b->getUserPointer() == nullptr) {
    return a->getRestitution() * b->getRestitution();
  }
  const PairMaterials& m = MaterialsOf(a);
  return IsWallPair(a, b) ? m.wall_restitution : m.vehicle_restitution;
}

btScalar CombinedFriction(const btCollisionObject* a, const btCollisionObject* b) {
  if (a->getUserPointer() == nullptr || b->getUserPointer() == nullptr) {
    return std::clamp(a->getFriction() * b->getFriction(), btScalar(-10), btScalar(10));
  }
  const PairMaterials& m = MaterialsOf(a);
  return IsWallPair(a, b) ? m.wall_friction : m.vehicle_friction;
}

// Into (-pi, pi]. A loop for the few turns met in a run (its rounding is what
// the tests' numbers were made with); far out, where 2 pi is below the
// angle's precision and the loop would never end, the remainder.
double WrapPi(double a) {
  if (std::abs(a) > 64.0 * M_PI) a = std::remainder(a, 2.0 * M_PI);
  while (a > M_PI) a -= 2.0 * M_PI;
  while (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

struct Vehicle {
  const core::VehicleSpec* spec = nullptr;
  std::unique_ptr<btConvexInternalShape> shape;  // a box, or a puck's cylinder
  std::unique_ptr<btRigidBody> body;
  double inertia_z = 0.0;
  double wheel_normal_n = 0.0;  // per wheel
  double caster_normal_n = 0.0;
  double wheel_speed_radps[2] = {0, 0};  // [left, right]
  MotorState motor[2];
  MotorCommand command;
  int sensor[2] = {0, 0};
  core::Rng noise[2] = {core::Rng(0, core::RandomStream::kSensorNoise),
                        core::Rng(0, core::RandomStream::kSensorNoise)};
  double heading_unwrapped = 0.0;
  double sensor_axis_cos = 1.0;  // of the sensors' outward angle
  double sensor_axis_sin = 0.0;
};

core::PlanarVelocity VelocityOf(const Vehicle& v) {
  const btVector3& lin = v.body->getLinearVelocity();
  return {lin.x(), lin.y(), v.body->getAngularVelocity().z()};
}

// A puck's cylinder, or the box of a robot's chassis or a cart.
std::unique_ptr<btConvexInternalShape> ShapeOf(const core::VehicleSpec& spec) {
  const btVector3 half(0.5 * spec.length_m, 0.5 * spec.width_m, 0.5 * spec.height_m);
  if (spec.body == core::BodyKind::kPuck) return std::make_unique<btCylinderShapeZ>(half);
  return std::make_unique<btBoxShape>(half);
}

double HeadingOf(const btRigidBody& body) {
  const btMatrix3x3& basis = body.getCenterOfMassTransform().getBasis();
  return std::atan2(basis[1][0], basis[0][0]);
}

class World {
 public:
  explicit World(const core::Scenario& sc);
  ~World();

  SimResult Run(const SimOptions& options);

 private:
  void ReadSensorsAndControl(Vehicle& v);
  // The light each sensor receives [counts], before the ADC's noise.
  std::array<double, 2> SensorCounts(const Vehicle& v) const;
  std::array<double, 2> CruisingWheelSpeeds(const Vehicle& v) const;
  bool Shadowed(const Vehicle& self, const btVector3& p, const core::Light& light) const;
  std::array<double, 3> ApplyFloorForces(Vehicle& v);
  std::array<double, 3> ApplyPassiveFloorForces(Vehicle& v);
  void ScanContacts(long step);
  void Record(long step, std::vector<core::TrajectorySample>* out);

  const core::Scenario& sc_;
  double dt_ = 0.0;
  PairMaterials materials_;
  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btDbvtBroadphase> broadphase_;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver_;
  std::unique_ptr<btDiscreteDynamicsWorld> world_;
  std::vector<Vehicle> vehicles_;
  std::vector<std::unique_ptr<btBoxShape>> wall_shapes_;
  std::vector<std::unique_ptr<btCollisionObject>> walls_;
  std::vector<core::PlanarVelocity> velocity_before_step_;
  std::vector<btVector3> centre_before_step_;
  std::vector<std::array<double, 3>> floor_force_;  // this step's, per vehicle
  std::vector<StepContact> this_step_;              // reused every step
  std::vector<BodyState> body_states_;              // reused every step
  std::unique_ptr<ContactEpisodes> episodes_;
};

// Debian's Bullet is built with its profiler on: every stepSimulation opens
// and closes a dozen named zones, each reading the clock. Nothing here reads
// the profile, so the zones are made no-ops (once per process; the pointers
// are Bullet's globals).
void IgnoreProfileZone(const char*) {}
void IgnoreProfileZoneEnd() {}
void SilenceBulletProfiler() {
  static const bool silenced = [] {
    btSetCustomEnterProfileZoneFunc(&IgnoreProfileZone);
    btSetCustomLeaveProfileZoneFunc(&IgnoreProfileZoneEnd);
    return true;
  }();
  (void)silenced;
}

World::World(const core::Scenario& sc) : sc_(sc), dt_(1.0 / sc.physics_rate_hz) {
  materials_ = {sc.collision_restitution, sc.collision_friction, sc.wall_restitution,
                sc.wall_friction};
  // Stateless functions of the objects' own data: safe with concurrent worlds.
  gCalculateCombinedRestitutionCallback = &CombinedRestitution;
  gCalculateCombinedFrictionCallback = &CombinedFriction;
  SilenceBulletProfiler();

  // Bullet's default pools (4096 manifolds and algorithms) are sized for
  // games; clearing them cost ~3 ms per simulation, as much as simulating a
  // second, and reconstruction runs hundreds. A few vehicles and walls need
  // a few dozen; Bullet allocates beyond the pool if ever needed.
  btDefaultCollisionConstructionInfo pools;
  pools.m_defaultMaxPersistentManifoldPoolSize = 64;
  pools.m_defaultMaxCollisionAlgorithmPoolSize = 64;
  config_ = std::make_unique<btDefaultCollisionConfiguration>(pools);
  dispatcher_ = std::make_unique<btCollisionDispatcher>(config_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  solver_ = std::make_unique<btSequentialImpulseConstraintSolver>();
  world_ = std::make_unique<btDiscreteDynamicsWorld>(dispatcher_.get(), broadphase_.get(),
                                                     solver_.get(), config_.get());
  world_->setGravity(btVector3(0, 0, 0));  // weight enters through the normal loads
  btContactSolverInfo& info = world_->getSolverInfo();
  info.m_restitutionVelocityThreshold = kRestitutionThresholdMps;
  // Penetration is always corrected by split impulses, which move the bodies
  // apart without changing their velocities. Bullet's default uses them only
  // for penetrations deeper than 4 cm and otherwise feeds the correction into
  // the velocities (Baumgarte), which adds energy and inflates restitution.
  info.m_splitImpulse = 1;
  info.m_splitImpulsePenetrationThreshold = 1.0;

  vehicles_.resize(sc.vehicles.size());
  for (std::size_t i = 0; i < sc.vehicles.size(); ++i) {
    const core::VehicleSpec& spec = sc.vehicles[i];
    Vehicle& v = vehicles_[i];
    v.spec = &spec;
    v.sensor_axis_cos = std::cos(core::RadFromDeg(spec.sensors.angle_deg));
    v.sensor_axis_sin = std::sin(core::RadFromDeg(spec.sensors.angle_deg));
    v.shape = ShapeOf(spec);
    v.shape->setMargin(kChassisMarginM);
    btVector3 inertia;
    v.shape->calculateLocalInertia(spec.mass_kg, inertia);
    v.inertia_z = inertia.z();
    btTransform start;
    start.setIdentity();
    start.setOrigin(btVector3(spec.start.x_m, spec.start.y_m, 0.5 * spec.height_m));
    start.setRotation(btQuaternion(btVector3(0, 0, 1), spec.start.heading_rad));
    // No motion state: nothing reads Bullet's interpolated transforms, and
    // keeping one costs a third integration of every body every step.
    btRigidBody::btRigidBodyConstructionInfo ci(spec.mass_kg, nullptr, v.shape.get(), inertia);
    ci.m_startWorldTransform = start;
    ci.m_linearDamping = 0.0;
    ci.m_angularDamping = 0.0;
    v.body = std::make_unique<btRigidBody>(ci);
    v.body->setLinearFactor(btVector3(1, 1, 0));
    v.body->setAngularFactor(btVector3(0, 0, 1));
    v.body->setActivationState(DISABLE_DEACTIVATION);
    v.body->setUserIndex(static_cast<int>(i));
    v.body->setUserPointer(&materials_);
    // Only touching contacts are solved: Bullet's speculative contacts (solved
    // while a gap remains) would apply restitution early and get it wrong.
    v.body->setContactProcessingThreshold(0.0);
    const double c = std::cos(spec.start.heading_rad), s = std::sin(spec.start.heading_rad);
    v.body->setLinearVelocity(btVector3(spec.start.speed_mps * c, spec.start.speed_mps * s, 0));
    world_->addRigidBody(v.body.get());

    const NormalLoads loads = StaticLoads(spec);
    v.wheel_normal_n = loads.wheel_n;
    v.caster_normal_n = loads.caster_n;
    v.heading_unwrapped = spec.start.heading_rad;
    for (int side = 0; side < 2; ++side) {
      v.noise[side] = core::Rng(sc.seed, core::RandomStream::kSensorNoise, 2 * i + side);
      v.wheel_speed_radps[side] = spec.start.speed_mps / spec.wheels.radius_m;
    }
  }

  for (std::size_t w = 0; w < sc.walls.size(); ++w) {
    const core::WallSegment& seg = sc.walls[w];
    const double len = std::hypot(seg.x2_m - seg.x1_m, seg.y2_m - seg.y1_m);
    auto shape = std::make_unique<btBoxShape>(
        btVector3(0.5 * len, 0.5 * kWallThicknessM, 0.5 * kWallHeightM));
    shape->setMargin(kChassisMarginM);
    auto obj = std::make_unique<btCollisionObject>();
    btTransform t;
    t.setIdentity();
    t.setOrigin(
        btVector3(0.5 * (seg.x1_m + seg.x2_m), 0.5 * (seg.y1_m + seg.y2_m), 0.5 * kWallHeightM));
    t.setRotation(
        btQuaternion(btVector3(0, 0, 1), std::atan2(seg.y2_m - seg.y1_m, seg.x2_m - seg.x1_m)));
    obj->setWorldTransform(t);
    obj->setCollisionShape(shape.get());
    obj->setUserIndex(WallUserIndex(static_cast<int>(w)));
    obj->setUserPointer(&materials_);
    world_->addCollisionObject(obj.get());
    wall_shapes_.push_back(std::move(shape));
    walls_.push_back(std::move(obj));
  }

  // A contact force is impulsive above what floor traction plus motors could
  // push with: twice the vehicles' weight times the floor friction, a bound no
  // motor-driven push exceeds (docs/formats.md, events.json).
  double weight_sum = 0.0;
  std::vector<double> masses, inertias;
  for (const Vehicle& v : vehicles_) {
    weight_sum += v.spec->mass_kg * kGravityMps2;
    masses.push_back(v.spec->mass_kg);
    inertias.push_back(v.inertia_z);
  }
  ContactEpisodes::Rules rules;
  rules.dt_s = dt_;
  rules.pulse_force_n = 2.0 * weight_sum * std::max(sc.floor_friction, 0.05);
  rules.pulse_gap_s = kPulseGapS;
  rules.episode_gap_s = kEpisodeGapS;
  episodes_ = std::make_unique<ContactEpisodes>(rules, std::move(masses), std::move(inertias));

  // The Arduino has run once before t = 0: the motors are already driven, and
  // the armature current is in steady state for the start speed. A cruising
  // robot starts at the steady speed of its program's mean command there
  // (CruisingWheelSpeeds; turning if the two sides differ), each driven tyre
  // already slipping as much as it must to pull the rolling resistance, so
  // that it does not settle in its first milliseconds.
  for (Vehicle& v : vehicles_) {
    ReadSensorsAndControl(v);
    if (v.spec->start.cruising) {
      double ground[2];
      const std::array<double, 2> wheel = CruisingWheelSpeeds(v);
      for (int side = 0; side < 2; ++side) {
        v.wheel_speed_radps[side] = wheel[side];
        ground[side] = CruisingGroundSpeed(*v.spec, wheel[side], sc.floor_friction);
      }
      const double speed = 0.5 * (ground[0] + ground[1]);
      const double h = v.spec->start.heading_rad;
      v.body->setLinearVelocity(btVector3(speed * std::cos(h), speed * std::sin(h), 0));
      v.body->setAngularVelocity(btVector3(0, 0, (ground[1] - ground[0]) / v.spec->wheels.track_m));
    }
    const int pwm[2] = {v.command.left, v.command.right};
    for (int side = 0; side < 2; ++side) {
      const core::MotorSpec& m = v.spec->motor;
      v.motor[side].current_a = pwm[side] > 0
                                    ? (m.supply_v * pwm[side] / 255.0 -
                                       m.back_emf_v_s_per_rad * v.wheel_speed_radps[side]) /
                                          m.resistance_ohm
                                    : 0.0;
    }
  }
}

World::~World() {
  for (auto& v : vehicles_) world_->removeRigidBody(v.body.get());
  for (auto& w : walls_) world_->removeCollisionObject(w.get());
}

// Is the light shadowed for a sensor at p? Bullet's ray-box test (btRayAabb)
// against every other body, each in its own frame, where it is an exact box.
bool World::Shadowed(const Vehicle& self, const btVector3& p, const core::Light& light) const {
  const btVector3 to(light.x_m, light.y_m, light.z_m);
  auto blocks = [&](const btCollisionObject& obj) {
    const btTransform& t = obj.getWorldTransform();
    btVector3 lo, hi;  // the shape's box in its own frame (a puck's: around its cylinder)
    obj.getCollisionShape()->getAabb(btTransform::getIdentity(), lo, hi);
    btScalar param = 1.0;
    btVector3 normal;
    return btRayAabb(t.invXform(p), t.invXform(to), lo, hi, param, normal);
  };
  for (const Vehicle& other : vehicles_) {
    if (&other != &self && blocks(*other.body)) return true;
  }
  for (const auto& wall : walls_) {
    if (blocks(*wall)) return true;
  }
  return false;
}

void World::ReadSensorsAndControl(Vehicle& v) {
  const std::array<double, 2> counts = SensorCounts(v);
  const double sigma = v.spec->sensors.noise_counts;
  for (int side = 0; side < 2; ++side) {
    v.sensor[side] = Adc(counts[side], sigma > 0.0 ? sigma * v.noise[side].Normal() : 0.0);
  }
  v.command = ControllerStep(v.spec->controller, v.sensor[0], v.sensor[1]);
}

std::array<double, 2> World::SensorCounts(const Vehicle& v) const {
  const core::SensorSpec& s = v.spec->sensors;
  std::array<double, 2> out{};
  const btTransform& tf = v.body->getCenterOfMassTransform();
  const double fx = tf.getBasis()[0][0], fy = tf.getBasis()[1][0];  // forward
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? 1.0 : -1.0;  // left sensor at +y
    const btVector3 p(tf.getOrigin().x() + s.x_m * fx - sign * s.y_m * fy,
                      tf.getOrigin().y() + s.x_m * fy + sign * s.y_m * fx, s.z_m);
    // The sensor axis: forward turned outward by angle_deg.
    const double ca = v.sensor_axis_cos, sa = sign * v.sensor_axis_sin;
    const double axis[3] = {ca * fx - sa * fy, sa * fx + ca * fy, 0.0};
    const double pos[3] = {p.x(), p.y(), p.z()};
    double counts = 0.0;
    for (const core::Light& light : sc_.lights) {
      const double c = LightContribution(s, pos, axis, light);
      if (c > 0.0 && !Shadowed(v, p, light)) counts += c;
    }
    out[side] = counts;
  }
  return out;
}

// The robot has been running before t = 0, its program commanding a noisy
// PWM every pass; the ~45 ms motor lag averages that, so each wheel turns at
// the steady speed of the mean drive, over the ADC's noise at the start pose
// (the first pass's draw alone would start it up to a count of PWM off, and
// then it would settle).
std::array<double, 2> World::CruisingWheelSpeeds(const Vehicle& v) const {
  const std::array<double, 2> counts = SensorCounts(v);
  const double sigma = v.spec->sensors.noise_counts;
  const auto left = AdcDistribution(counts[0], sigma), right = AdcDistribution(counts[1], sigma);
  std::array<double, 256> share_left{}, share_right{};
  for (const auto& [sl, pl] : left) {
    for (const auto& [sr, pr] : right) {
      const MotorCommand c = ControllerStep(v.spec->controller, sl, sr);
      share_left[c.left] += pl * pr;
      share_right[c.right] += pl * pr;
    }
  }
  return {DitheredWheelSpeed(*v.spec, share_left, sc_.floor_friction),
          DitheredWheelSpeed(*v.spec, share_right, sc_.floor_friction)};
}

// A passive body (docs/simulation.md): Coulomb friction mu m g opposite its
// velocity, regularised below kSlipRegularisationMps as the tyres' is, and
// its spin slowed by the same friction spread evenly over its footprint (a
// disc's torque (2/3) R mu m g; a box is taken as the disc of its area).
std::array<double, 3> World::ApplyPassiveFloorForces(Vehicle& v) {
  const core::VehicleSpec& spec = *v.spec;
  const double friction = sc_.floor_friction * spec.mass_kg * kGravityMps2;
  const btVector3& lin = v.body->getLinearVelocity();
  const double k = friction / std::max(std::hypot(lin.x(), lin.y()), kSlipRegularisationMps);
  const double radius = spec.body == core::BodyKind::kPuck
                            ? 0.5 * spec.length_m
                            : std::sqrt(spec.length_m * spec.width_m / M_PI);
  const double arm = 2.0 / 3.0 * radius;
  const double omega = v.body->getAngularVelocity().z();
  const double torque =
      -friction * arm * omega / std::max(std::abs(omega) * arm, kSlipRegularisationMps);
  const btVector3 force(-k * lin.x(), -k * lin.y(), 0.0);
  v.body->applyCentralForce(force);
  v.body->applyTorque(btVector3(0, 0, torque));
  return {force.x(), force.y(), torque};
}

std::array<double, 3> World::ApplyFloorForces(Vehicle& v) {
  const core::VehicleSpec& spec = *v.spec;
  if (spec.passive()) return ApplyPassiveFloorForces(v);
  const double mu = sc_.floor_friction;
  const btVector3& lin = v.body->getLinearVelocity();
  const double omega = v.body->getAngularVelocity().z();
  const btMatrix3x3& basis = v.body->getCenterOfMassTransform().getBasis();
  const double fx = basis[0][0], fy = basis[1][0];  // forward (unit: planar rotation)
  const double lx = -fy, ly = fx;                   // left
  double force_x = 0.0, force_y = 0.0, torque_z = 0.0;
  auto apply_at = [&](double rx, double ry, double Fx, double Fy) {
    force_x += Fx;
    force_y += Fy;
    torque_z += rx * Fy - ry * Fx;
  };

  const double r = spec.wheels.radius_m;
  const double J = spec.wheels.inertia_kg_m2;
  const int pwm[2] = {v.command.left, v.command.right};
  for (int side = 0; side < 2; ++side) {
    const double y = (side == 0 ? 0.5 : -0.5) * spec.wheels.track_m;
    const double rx = spec.wheels.axle_x_m * fx + y * lx;
    const double ry = spec.wheels.axle_x_m * fy + y * ly;
    const double vpx = lin.x() - omega * ry, vpy = lin.y() + omega * rx;
    const double v_long = vpx * fx + vpy * fy;
    const double v_lat = vpx * lx + vpy * ly;
    double& w = v.wheel_speed_radps[side];
    const double tau = StepMotor(spec.motor, pwm[side], w, dt_, &v.motor[side]);
    const double grip = mu * v.wheel_normal_n;
    const double slip_long = v_long - w * r;
    const double k = FrictionStiffness(grip, std::sqrt(slip_long * slip_long + v_lat * v_lat));
    // Wheel spin, implicit in the tyre force: J dw/dt = tau - r F_long,
    // F_long = k (w r - v_long).
    w = (J * w + dt_ * (tau + k * r * v_long)) / (J + dt_ * k * r * r);
    double f_long = k * (w * r - v_long);
    double f_lat = -k * v_lat;
    // Friction circle: the secant stiffness came from the slip before the
    // update; never exceed mu N.
    const double f_mag = std::sqrt(f_long * f_long + f_lat * f_lat);
    if (f_mag > grip && f_mag > 0.0) {
      f_long *= grip / f_mag;
      f_lat *= grip / f_mag;
    }
    // Rolling resistance opposes rolling; a frictionless floor has none.
    const double c_rr = std::min(spec.wheels.rolling_resistance, mu);
    f_long -= c_rr * v.wheel_normal_n * v_long / std::max(std::abs(v_long), kSlipRegularisationMps);
    apply_at(rx, ry, f_long * fx + f_lat * lx, f_long * fy + f_lat * ly);
  }
  {
    const double rx = spec.caster.x_m * fx, ry = spec.caster.x_m * fy;
    const double vpx = lin.x() - omega * ry, vpy = lin.y() + omega * rx;
    const double speed = std::sqrt(vpx * vpx + vpy * vpy);
    const double c = std::min(spec.caster.rolling_resistance, mu) * v.caster_normal_n;
    const double k = c / std::max(speed, kSlipRegularisationMps);
    apply_at(rx, ry, -k * vpx, -k * vpy);
  }
  v.body->applyCentralForce(btVector3(force_x, force_y, 0));
  v.body->applyTorque(btVector3(0, 0, torque_z));
  return {force_x, force_y, torque_z};
}

void World::ScanContacts(long step) {
  const int n = dispatcher_->getNumManifolds();
  this_step_.clear();
  for (int m = 0; m < n; ++m) {
    const btPersistentManifold* manifold = dispatcher_->getManifoldByIndexInternal(m);
    const int ia = manifold->getBody0()->getUserIndex();
    const int ib = manifold->getBody1()->getUserIndex();
    if (ia < 0 && ib < 0) continue;
    // Key: (lower vehicle, other vehicle) or (vehicle, -1 - wall). `flip` when
    // Bullet's body 0 is not the key's first member.
    std::pair<int, int> key;
    bool flip = false;
    if (ia >= 0 && ib >= 0) {
      key = {std::min(ia, ib), std::max(ia, ib)};
      flip = ia > ib;
    } else {
      key = ia >= 0 ? std::make_pair(ia, ib) : std::make_pair(ib, ia);
      flip = ia < 0;
    }
    for (int p = 0; p < manifold->getNumContacts(); ++p) {
      const btManifoldPoint& pt = manifold->getContactPoint(p);
      if (pt.getDistance() > 0.0 || pt.m_appliedImpulse <= 0.0) continue;
      // Impulse on body 0: along normalWorldOnB, plus the friction impulses.
      btVector3 j = pt.m_normalWorldOnB * pt.m_appliedImpulse +
                    pt.m_lateralFrictionDir1 * pt.m_appliedImpulseLateral1 +
                    pt.m_lateralFrictionDir2 * pt.m_appliedImpulseLateral2;
      // Normal from the key's first member toward the second.
      btVector3 normal = -pt.m_normalWorldOnB;
      if (flip) {
        j = -j;
        normal = -normal;
      }
      auto found = std::find_if(this_step_.begin(), this_step_.end(),
                                [&](const StepContact& c) { return c.key == key; });
      if (found == this_step_.end()) {
        this_step_.emplace_back();
        found = this_step_.end() - 1;
        found->key = key;
      }
      StepContact& sc = *found;
      const btVector3 pos = 0.5 * (pt.getPositionWorldOnA() + pt.getPositionWorldOnB());
      sc.impulse[0] += j.x();
      sc.impulse[1] += j.y();
      // Angular impulse about each member's centre: r × j (the second gets -j).
      // Bullet's contact points and lever arms are from before the step's
      // integration, so the centres are too.
      const btVector3& ca = centre_before_step_[key.first];
      sc.angular[0] += (pos.x() - ca.x()) * j.y() - (pos.y() - ca.y()) * j.x();
      if (key.second >= 0) {
        const btVector3& cb = centre_before_step_[key.second];
        sc.angular[1] -= (pos.x() - cb.x()) * j.y() - (pos.y() - cb.y()) * j.x();
      }
      sc.point_weighted[0] += pt.m_appliedImpulse * pos.x();
      sc.point_weighted[1] += pt.m_appliedImpulse * pos.y();
      sc.normal_weighted[0] += pt.m_appliedImpulse * normal.x();
      sc.normal_weighted[1] += pt.m_appliedImpulse * normal.y();
      sc.weight += pt.m_appliedImpulse;
    }
  }
  if (this_step_.empty() && !episodes_->Busy()) return;
  body_states_.resize(vehicles_.size());
  for (std::size_t i = 0; i < vehicles_.size(); ++i) {
    const btRigidBody& body = *vehicles_[i].body;
    const btVector3& c = body.getCenterOfMassPosition();
    body_states_[i] = {VelocityOf(vehicles_[i]), c.x(), c.y(), HeadingOf(body)};
  }
  episodes_->AddStep(step, this_step_, velocity_before_step_, body_states_, floor_force_);
}

void World::Record(long step, std::vector<core::TrajectorySample>* out) {
  for (std::size_t i = 0; i < vehicles_.size(); ++i) {
    Vehicle& v = vehicles_[i];
    // Unwrapped here, at the output rate: a vehicle turns far less than half a
    // turn between two samples.
    v.heading_unwrapped += WrapPi(HeadingOf(*v.body) - WrapPi(v.heading_unwrapped));
    const btVector3& p = v.body->getCenterOfMassPosition();
    const core::PlanarVelocity vel = VelocityOf(v);
    core::TrajectorySample s;
    s.t_s = step * dt_;
    s.vehicle = static_cast<int>(i);
    s.x_m = p.x();
    s.y_m = p.y();
    s.heading_rad = v.heading_unwrapped;
    s.vx_mps = vel.vx_mps;
    s.vy_mps = vel.vy_mps;
    s.omega_radps = vel.omega_radps;
    s.pwm_left = v.command.left;
    s.pwm_right = v.command.right;
    s.sensor_left = v.sensor[0];
    s.sensor_right = v.sensor[1];
    out->push_back(s);
  }
}

SimResult World::Run(const SimOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  SimResult result;
  const long total_steps = std::lround(sc_.duration_s * sc_.physics_rate_hz);
  const long output_every = std::max(1L, std::lround(sc_.physics_rate_hz / sc_.output_rate_hz));
  std::vector<long> control_every(vehicles_.size());
  for (std::size_t i = 0; i < vehicles_.size(); ++i) {
    control_every[i] =
        std::max(1L, std::lround(sc_.physics_rate_hz / vehicles_[i].spec->controller.rate_hz));
  }
  if (options.record_trajectory) {
    result.trajectory.reserve((total_steps / output_every + 2) * vehicles_.size());
  }
  velocity_before_step_.resize(vehicles_.size());
  floor_force_.resize(vehicles_.size());
  centre_before_step_.resize(vehicles_.size());

  for (long step = 0; step < total_steps; ++step) {
    if (options.record_trajectory && step % output_every == 0) Record(step, &result.trajectory);
    for (std::size_t i = 0; i < vehicles_.size(); ++i) {
      Vehicle& v = vehicles_[i];
      // step 0's controller pass ran in the constructor (before t = 0).
      if (step > 0 && step % control_every[i] == 0 && !v.spec->passive()) {
        ReadSensorsAndControl(v);
      }
      velocity_before_step_[i] = VelocityOf(v);
      centre_before_step_[i] = v.body->getCenterOfMassPosition();
      floor_force_[i] = ApplyFloorForces(v);
      if (options.record_floor_forces) result.floor_forces.push_back(floor_force_[i]);
    }
    world_->stepSimulation(dt_, 0, dt_);
    ScanContacts(step + 1);
  }
  if (options.record_trajectory && total_steps % output_every == 0) {
    Record(total_steps, &result.trajectory);
  }
  episodes_->Finish(&result.collisions, &result.wall_contacts);
  result.summary.steps = total_steps;
  result.summary.simulated_s = total_steps * dt_;
  result.summary.collisions = static_cast<int>(result.collisions.size());
  result.summary.wall_contacts = static_cast<int>(result.wall_contacts.size());
  result.summary.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace

std::string SimSummary::BriefReport() const {
  char text[256];
  std::snprintf(text, sizeof(text),
                "simulated %.3f s in %ld steps (%.1f ms, %.0fx real time); %d collision(s), "
                "%d wall contact(s)",
                simulated_s, steps, wall_s * 1e3, wall_s > 0 ? simulated_s / wall_s : 0.0,
                collisions, wall_contacts);
  return text;
}

SimResult Simulate(const core::Scenario& scenario, const SimOptions& options) {
  options.Check();
  core::Scenario staged = scenario;
  std::vector<StagingNote> staging = ResolveStaging(&staged);
  World world(staged);
  SimResult result = world.Run(options);
  result.staging = std::move(staging);
  return result;
}

}  // namespace crashlab::sim
