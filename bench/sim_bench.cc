// Simulation speed: crashlab's full simulator (motors, tyre forces, sensors
// with ray-traced shadows, controllers, contact reports, trajectory) against
// bare Bullet stepping the same two bodies in the same world at the same rate,
// with nothing else. Prints simulated seconds per wall second for both and
// their ratio (target >= 0.9; and >= 200x real time for crashlab).
//
//   build/bench/sim_bench [SCENARIO]   (default datasets/scenarios/t-bone.yaml)
//
// Both run single-threaded (one core), 7 interleaved repetitions each; the
// ratio is of the medians.
#include <benchmark/benchmark.h>
#include <btBulletDynamicsCommon.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "bench/bench_util.h"
#include "core/scenario.h"
#include "sim/simulation.h"

namespace {

crashlab::core::Scenario g_scenario;

void BM_Crashlab(benchmark::State& state) {
  double simulated = 0.0;
  for (auto _ : state) {
    const crashlab::sim::SimResult r = crashlab::sim::Simulate(g_scenario);
    benchmark::DoNotOptimize(r.trajectory.data());
    simulated += r.summary.simulated_s;
  }
  state.counters["sim_s_per_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}

// The floor forces of one crashlab run, replayed by the baseline so that Bullet
// steps exactly the same motion and the same contacts.
std::vector<std::array<double, 3>> g_floor_forces;
std::vector<crashlab::core::TrajectorySample> g_start;  // each vehicle's state at t = 0

// The same bodies (boxes of the same size and mass, planar, the same start
// velocities, the same solver settings), driven by the recorded floor forces,
// stepped by Bullet alone.
void BM_BareBullet(benchmark::State& state) {
  const double dt = 1.0 / g_scenario.physics_rate_hz;
  const std::size_t n = g_scenario.vehicles.size();
  const long steps = std::lround(g_scenario.duration_s * g_scenario.physics_rate_hz);
  double simulated = 0.0;
  for (auto _ : state) {
    btDefaultCollisionConfiguration config;
    btCollisionDispatcher dispatcher(&config);
    btDbvtBroadphase broadphase;
    btSequentialImpulseConstraintSolver solver;
    btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
    world.setGravity(btVector3(0, 0, 0));
    world.getSolverInfo().m_restitutionVelocityThreshold = 1e-3;
    world.getSolverInfo().m_splitImpulsePenetrationThreshold = 1.0;
    std::vector<std::unique_ptr<btBoxShape>> shapes;
    std::vector<std::unique_ptr<btDefaultMotionState>> motions;
    std::vector<std::unique_ptr<btRigidBody>> bodies;
    for (const auto& v : g_scenario.vehicles) {
      shapes.push_back(std::make_unique<btBoxShape>(
          btVector3(0.5 * v.length_m, 0.5 * v.width_m, 0.5 * v.height_m)));
      shapes.back()->setMargin(0.001);
      btVector3 inertia;
      shapes.back()->calculateLocalInertia(v.mass_kg, inertia);
      btTransform t;
      t.setIdentity();
      t.setOrigin(btVector3(v.start.x_m, v.start.y_m, 0.5 * v.height_m));
      t.setRotation(btQuaternion(btVector3(0, 0, 1), v.start.heading_rad));
      motions.push_back(std::make_unique<btDefaultMotionState>(t));
      btRigidBody::btRigidBodyConstructionInfo ci(v.mass_kg, motions.back().get(),
                                                  shapes.back().get(), inertia);
      bodies.push_back(std::make_unique<btRigidBody>(ci));
      btRigidBody& b = *bodies.back();
      b.setLinearFactor(btVector3(1, 1, 0));
      b.setAngularFactor(btVector3(0, 0, 1));
      b.setActivationState(DISABLE_DEACTIVATION);
      b.setContactProcessingThreshold(0.0);
      b.setRestitution(std::sqrt(g_scenario.collision_restitution));
      b.setFriction(std::sqrt(g_scenario.collision_friction));
      // The start velocities crashlab's run began with (a cruising start's
      // speed comes from the motors, not from the file).
      const crashlab::core::TrajectorySample& s0 = g_start[bodies.size() - 1];
      b.setLinearVelocity(btVector3(s0.vx_mps, s0.vy_mps, 0));
      b.setAngularVelocity(btVector3(0, 0, s0.omega_radps));
      world.addRigidBody(&b);
    }
    for (long i = 0; i < steps; ++i) {
      for (std::size_t v = 0; v < n; ++v) {
        const auto& f = g_floor_forces[i * n + v];
        bodies[v]->applyCentralForce(btVector3(f[0], f[1], 0));
        bodies[v]->applyTorque(btVector3(0, 0, f[2]));
      }
      world.stepSimulation(dt, 0, dt);
    }
    benchmark::DoNotOptimize(bodies[0]->getCenterOfMassPosition());
    for (auto& b : bodies) world.removeRigidBody(b.get());
    simulated += steps * dt;
  }
  state.counters["sim_s_per_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}

}  // namespace

int main(int argc, char** argv) {
  // Interleave the repetitions of the two, so drift in machine load hits both alike.
  std::vector<char*> args;
  crashlab::bench::InitializeInterleaved(argc, argv, args);
  const std::string path = argc > 1 ? argv[1] : "datasets/scenarios/t-bone.yaml";
  g_scenario = crashlab::core::LoadScenario(path);
  crashlab::sim::SimOptions record;
  record.record_floor_forces = true;
  const crashlab::sim::SimResult recorded = crashlab::sim::Simulate(g_scenario, record);
  g_floor_forces = recorded.floor_forces;
  g_start.assign(recorded.trajectory.begin(),
                 recorded.trajectory.begin() + static_cast<long>(g_scenario.vehicles.size()));
  // Medians of 7 interleaved repetitions: the two cores of this machine are shared.
  for (auto* b : {benchmark::RegisterBenchmark("BM_BareBullet", BM_BareBullet),
                  benchmark::RegisterBenchmark("BM_Crashlab", BM_Crashlab)}) {
    b->Unit(benchmark::kMillisecond)->MinTime(0.5)->Repetitions(7)->ReportAggregatesOnly(true);
  }
  crashlab::bench::MedianReporter reporter("sim_s_per_s");
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const double crashlab = reporter.Median("BM_Crashlab"), bare = reporter.Median("BM_BareBullet");
  std::printf(
      "\n%s at %.0f Hz: crashlab %.0fx real time, bare Bullet %.0fx; ratio %.3f "
      "(target >= 0.9, and crashlab >= 200x)\n",
      g_scenario.name.c_str(), g_scenario.physics_rate_hz, crashlab, bare,
      bare > 0 ? crashlab / bare : 0.0);
  return 0;
}
