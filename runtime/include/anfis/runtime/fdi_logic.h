// The decision logic of the paper's fault detection and identification (sections VI and VII,
// Eq. (16) to Eq. (23)), for the firmware loop that runs once per sample (1 s).
//
// Inputs are scalars the caller computes each sample: measured levels and dedicated-observer
// estimates x^_ij (cm), multiple-model observer estimates (cm) and the u1 loop current (mA). The
// observers themselves live elsewhere (dedicated_observer.h); this header only decides.
//
//   fdi_decision.h      memoryless: sensor decision functions, Eq. (17) and Eq. (18); MMO error and
//                       decision functions, Eq. (20) to Eq. (22).
//   fdi_confirmation.h  stateful, latched: F_ACT of Eq. (19), sensor alarms, the live-zero check
//                       of the u1 loop, and the three-MMO confirmation of Eq. (23).
//
// Indices are 0-based (state 0 = tank 1, sensor 0 = h1); comments use the paper's 1-based names.
// No heap, no exceptions, no I/O; every object owns only its few scalars. Instantiated for float
// and double.
#pragma once

#include "anfis/runtime/fdi_confirmation.h"
#include "anfis/runtime/fdi_decision.h"
