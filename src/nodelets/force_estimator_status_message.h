#pragma once

// The force estimator's state as a passive_force_control/ForceEstimatorStatus message.
#include "passive_force_control/ForceEstimatorStatus.h"
#include "passive_force_control/estimation/estimator_monitor.h"
#include "passive_force_control/estimation/hover_offset_calibration.h"
#include "passive_force_control/estimation/usque_force_estimator.h"

namespace passive_force_control {

/// Every field but the header (the caller stamps it); `c`: the run's counters (monitor totals).
void fillForceEstimatorStatus(const estimation::UsqueForceEstimator& estimator,
                              const estimation::EstimatorCounters& c,
                              const estimation::HoverOffsetCalibration& calibration,
                              ForceEstimatorStatus* st);

}  // namespace passive_force_control
