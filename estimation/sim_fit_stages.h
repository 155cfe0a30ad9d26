// Internal to estimation/: FitBySimulation's stages, in the order Run() takes
// them. The set-up lives in sim_fit.cc, the solves in sim_fit_solve.cc, the
// uncertainties and the result in sim_fit_uncertainty.cc.
#pragma once

#include <atomic>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/random.h"
#include "core/scenario.h"
#include "estimation/sim_fit.h"
#include "estimation/sim_fit_layout.h"
#include "estimation/sim_fit_residual.h"

namespace crashlab::estimation::internal {

class SimulationFit {
 public:
  // Checks `options` (core::InputError); keeps references to the arguments,
  // which must outlive Run().
  SimulationFit(const core::Scenario& scenario, const std::vector<VehicleTrack>& tracks,
                const std::string& source, const SimFitOptions& options);

  // Runs every stage once; the result of FitBySimulation.
  SimFitResult Run();

 private:
  // A profile of one fitted scalar: {value, lowest cost} with every other
  // parameter refitted.
  struct Profile {
    SceneScalar scalar;
    std::vector<std::pair<double, double>> points;
    std::vector<ParameterBlocks> solutions;  // parallel to points: everything refitted there
  };

  // --- set-up (sim_fit.cc)
  // Tracks matched to vehicles by name, t0 and t1, the observations.
  void MatchTracks();
  // Each start from a kinematic fit of its track's opening window (or the
  // scenario's), the drive a supply voltage when cruising.
  std::vector<VehicleStart> GuessStarts() const;
  void GuessSupplies(std::vector<VehicleStart>* starts) const;

  // --- solving (sim_fit_solve.cc)
  // One Levenberg-Marquardt solve from `params` (updated in place) against
  // `observations` over `duration_s`, `held` constant.
  struct Solved {
    double final_cost;
    std::string brief_report;
  };
  // Its simulations on `jobs` threads (options_.jobs unless given).
  Solved Solve(const std::vector<Observation>& observations, ParameterBlocks* params,
               double duration_s, std::optional<SceneScalar> held = std::nullopt,
               std::optional<int> jobs = std::nullopt);
  // The first time the tracks' centres come within the vehicles' reach.
  double FirstPossibleContact() const;
  // Stage 1: the starts from the observations before any possible contact.
  void FitBeforeContact();
  // Keeps the observations up to post_contact_window_s after the impact.
  void KeepPostContactWindow();
  // Each fitted scalar from a scan over its range, the starts held.
  void ScanScalars();
  // Stage 2: every kept observation, from the stage-1 result and
  // perturbations of it; the best becomes best_.
  void SolveFromStarts();

  // --- uncertainties and the result (sim_fit_uncertainty.cc)
  // The chi-square of a cost is 2 cost / ChiSquareScale().
  double ChiSquareScale() const;
  // (1 + rho) / (1 - rho) for the residuals' lag-one correlation rho.
  double CorrelationFactor(const ParameterBlocks& params);
  // Each fitted scalar held at offsets from its best value, everything else
  // refitted; a point that beats the best solution becomes it.
  void ProfileScalars();
  // Cramer-Rao bounds on the scalars' sigmas from a secant Fisher matrix.
  void CramerRaoBounds();
  // The fitted simulation against every observation.
  void WholeTrackResidual();
  // The covariance at the best solution, every estimate and the warnings.
  void AssembleResult();
  // result_.impact, from the full covariance of the parameters (row-major,
  // ParameterCount() square, in block order; null when not available) times
  // scale^2.
  void ImpactOfFit(const std::vector<double>* covariance, double scale);
  // Each vehicle's start beside what the tracks and the robot allow: the
  // fitted simulation's state where a vehicle is first tracked after t0_
  // (SimFitVehicle::at_first_seen) and at the first collision (at_impact),
  // and result_.failure for a robot's start speed beyond its motors' reach.
  void CheckStarts();
  // A vehicle's estimates from its covariance block (nullptr: none).
  SimFitVehicle VehicleEstimate(std::size_t v, const double* cov, double scale);
  // A scalar's estimate and interval from its profile.
  Estimate ScalarEstimate(const Profile& profile, std::optional<double> sigma_bound,
                          std::vector<std::pair<double, double>>* profile_out);

  std::vector<double> ResidualsAt(const core::Scenario& settings,
                                  const std::vector<Observation>& observations,
                                  const ParameterBlocks& params);
  // Progress: `count` more steps done (from any thread).
  void Step(int count = 1);

  const core::Scenario& scenario_;
  const std::vector<VehicleTrack>& tracks_;
  const std::string& source_;
  const SimFitOptions& options_;
  const ParameterLayout layout_;
  const double z_;  // of the 95 % intervals
  core::Rng rng_;   // the perturbed starts
  int total_steps_ = 0, steps_done_ = 0;
  std::mutex progress_mutex_;
  std::atomic<int> simulations_{0};  // result_.simulations, counted from every thread

  std::vector<const VehicleTrack*> track_of_;  // per vehicle
  double t0_ = 0.0, t1_ = 0.0;                 // first and last observation [s]
  double t_contact_ = 0.0;                     // first possible contact [s]
  std::vector<Observation> obs_;               // fitted
  std::vector<Observation> all_obs_;           // every one
  core::Scenario base_;                        // the scenario simulated, its duration the fit's
  double whole_duration_s_ = 0.0;              // of every observation
  ParameterBlocks seed_;                       // where the next stage starts
  ParameterBlocks stage1_;                     // the starts fitted before any contact
  ParameterBlocks best_;                       // the best solution so far
  double best_cost_ = 1e300;
  int dof_ = 0;                   // degrees of freedom of the best solution
  bool rows_have_sigma_ = false;  // every point has its own sigma_m
  double correlation_ = 1.0;      // set once the best solution is final
  std::vector<Profile> profiles_;
  SimFitResult result_;
};

}  // namespace crashlab::estimation::internal
