// A momentum problem's answer as a teacher gives it, and a student's answer
// graded against it.
//
// The answer: every solved unknown in words ("car2 after the impact: 8.5 m/s
// at -146 deg, 34 deg south of west"), the energy lost, rounded to the given
// data's significant figures (MomentumProblem::significant_figures), with
// the propagated 1-sigma where the problem gives sigmas.
//
// A student's answer ("car2: 12.0 m/s at 53 deg", "energy lost: 8.8e4 J") is
// read as homework's grading reads every answer (homework::ParseAnswer: the
// same numbers, units and labels), compared with the key within a tolerance (relative for speeds
// and energies, absolute for headings, widened to 2 sigma where the key has one), and, when it is
// wrong, tested against the common slips: units (cm/s, km/h, kJ), the heading from north or
// clockwise, the direction reversed, the angle from the nearest axis without its quadrant, one
// body's momentum left out, speeds added as numbers, kinetic energy without the square or the 1/2,
// after - before for the energy lost. docs/momentum.md lists them.
#pragma once

#include <string>

#include "estimation/momentum.h"

namespace crashlab::estimation {

struct MomentumAnswerOptions {
  double speed_rtol = 0.02;       // relative tolerance of a speed [-]
  double heading_atol_deg = 2.0;  // absolute tolerance of a heading [deg]
  double energy_rtol = 0.02;      // relative tolerance of an energy [-]
  // Throws core::InputError naming the flag for a tolerance not in (0, 1] or
  // (0, 90] deg.
  void Check() const;
};

// The answer in words, one line each: the solved unknowns, the energy lost,
// how the problem is determined and to how many significant figures.
std::string MomentumAnswerText(const MomentumProblem& problem, const MomentumSolution& solution);

struct MomentumGrade {
  bool correct = false;
  std::string question;   // "car2 after the impact", "energy lost"
  std::string answer;     // the student's, as read
  std::string key;        // the key, rounded as MomentumAnswerText does
  std::string tolerance;  // "2 % and 2 deg"
  std::string slip;       // the likely slip of a wrong answer; empty: none found
  std::string feedback;   // what the heading and the speed each got (or the energy)

  // "correct" or "not correct", then the key, the tolerance and the slip.
  std::string Text() const;
};

// Grades `answer` ("NAME[ before| after]: SPEED [UNIT] [at HEADING [deg|rad]]"
// or "energy lost: ENERGY [J|kJ]"; a body without a phase means the phase
// with unknowns, else after). Units: any speed or energy unit of
// homework::FindUnit, m/s and J when none is written. Throws core::InputError naming "--answer" for
// text it cannot read or a body the problem does not have.
MomentumGrade GradeMomentumAnswer(const MomentumProblem& problem, const MomentumSolution& solution,
                                  const std::string& answer,
                                  const MomentumAnswerOptions& options = {});

// `x` rounded to `figures` significant figures, in plain notation
// (87820 at 2 -> "88000", 0.0123 at 2 -> "0.012").
std::string RoundToFigures(double x, int figures);

}  // namespace crashlab::estimation
