// What homework make and check share in the pipeline: a collision's outcome
// from a reconstruction or from a Tracker project's marks (the estimation
// stages feeding homework/), and the variations applied to a problem or a
// scenario. The homework domain itself is homework/.
#pragma once

#include <string>

#include "estimation/reconstruction.h"
#include "homework/key.h"

namespace crashlab::pipeline::hw {

// The reconstruction's impact as an outcome. Throws core::InputError naming
// `source` when it found no impact.
homework::Outcome OutcomeFromReconstruction(const estimation::Reconstruction& r,
                                            const std::string& source);
// The marks of a Tracker project (its text) fitted: the collision they
// imply (or, without a contact in them, the motion either side of
// clip.impact_t_s). A track missing by name is taken by its place among the
// point-mass tracks. Throws core::InputError naming `source` for a project that is not
// one, has too few marks, or no collision in them.
homework::Outcome OutcomeFromTrk(const std::string& text, const std::string& source,
                                 const homework::ClipInfo& clip);

}  // namespace crashlab::pipeline::hw
