// The estimate of every estimator of estimation/: core's one shape
// (core/estimate.h), named here as estimation's code has always named it.
#pragma once

#include "core/estimate.h"

namespace crashlab::estimation {

using core::Estimate;
using core::MakeEstimate;

}  // namespace crashlab::estimation
