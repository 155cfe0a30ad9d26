// A solved momentum problem as a homework outcome, so that its answers can be
// graded (homework/outcome.h, homework/grading.h). In crashlab_pipeline (no
// video): `homework make` uses it, and so can `crashlab momentum --answer`.
#pragma once

#include "estimation/momentum.h"
#include "homework/outcome.h"

namespace crashlab::pipeline {

// Each body's velocity before and after (with the solution's sigmas where it
// has them) and the energy lost; impulse and momentum follow from the bodies.
homework::Outcome MomentumOutcome(const estimation::MomentumSolution& solution);

}  // namespace crashlab::pipeline
