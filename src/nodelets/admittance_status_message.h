#pragma once

// The admittance controller's state as a passive_force_control/AdmittanceStatus message.
#include "passive_force_control/AdmittanceCoupling.h"
#include "passive_force_control/AdmittanceStatus.h"
#include "passive_force_control/admittance/admittance_runner.h"

namespace passive_force_control {

/// Every field but the header (the caller stamps it).
void fillAdmittanceStatus(const admittance::AdmittanceRunner& runner, AdmittanceStatus* s);
/// Every field but the header of the MPC's fixed-size coupling message.
void fillAdmittanceCoupling(const admittance::AdmittanceRunner& runner, AdmittanceCoupling* c);

}  // namespace passive_force_control
