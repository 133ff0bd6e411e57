// The nonlinear three-tank model, eq. (1), and its steady states.
//
// dh1/dt = (q_cv1 + q_ext1 - q12 - q_d1) / A1
// dh2/dt = (q12 + q_ext2 - q23 - q_d2) / A2
// dh3/dt = (q23 + q_cv2 + q_ext3 - q3 - q_d3) / A3
// with q12 = beta12 a12 sgn(h1-h2) sqrt(2 g |h1-h2|) (flow reverses when h2 > h1), likewise q23,
// q3 = beta3 a3 sqrt(2 g h3), drains q_di = beta_di a_di sqrt(2 g h_i) while open, and
// q_cv1 = k1 u1, q_cv2 = k2 u2 (eq. (1)'s k1 u1 / A1 and k2 u2 / A3 terms). Levels below 0 count
// as 0 in the heads. All units cm, cm^2, cm^3/s, %.
#pragma once

#include <array>

#include "anfis/plant/plant_parameters.h"

namespace anfis::plant {

using Levels = std::array<double, 3>;  // h1, h2, h3 in cm

// What enters and leaves the tanks besides the interaction flows.
struct PlantInput {
  double cv1_flow_cm3_s = 0;  // into tank 1 (k1 * CV1 position, 0 when pump P1 is off)
  double cv2_flow_cm3_s = 0;  // into tank 3 (k2 * CV2 position)
  std::array<double, 3> extra_inflow_cm3_s{0, 0, 0};    // inflow disturbances
  std::array<bool, 3> drain_open{false, false, false};  // V5, V6, V7
};

struct TankFlows {
  double q12 = 0;                         // T1 -> T2 (negative when it flows back)
  double q23 = 0;                         // T2 -> T3
  double q3 = 0;                          // T3 -> sump
  std::array<double, 3> drain{0, 0, 0};   // through V5-V7
  std::array<double, 3> inflow{0, 0, 0};  // everything entering each tank from outside
};

// Signed orifice flow beta a sgn(dh) sqrt(2 g |dh|).
double OrificeFlow(double beta_times_area, double gravity, double head_cm);

TankFlows ComputeFlows(const PlantParameters& p, const Levels& h, const PlantInput& in);
// Eq. (1): level rates in cm/s for the given flows.
Levels LevelRates(const PlantParameters& p, const TankFlows& f);
Levels LevelRates(const PlantParameters& p, const Levels& h, const PlantInput& in);

// An operating point: levels and the valve commands that hold them.
struct OperatingPoint {
  Levels h{0, 0, 0};
  double u1_pct = 0;
  double u2_pct = 0;
};

// Steady state for fixed valve commands (and disturbances in `extra`, whose cv flows are
// ignored). Solved by damped Newton on eq. (1); throws Error when the steady state does not
// exist inside the tanks or Newton fails. Every returned level satisfies |dh/dt| < 1e-12.
OperatingPoint SolveSteadyState(const PlantParameters& p, double u1_pct, double u2_pct,
                                const PlantInput& extra = {});

// The steady state that holds h3 at `h3_cm` with u2 fixed, solving for u1 (the paper's
// regulation problem). Throws Error when u1 would leave [0, 100] %.
OperatingPoint SolveOperatingPointForH3(const PlantParameters& p, double h3_cm, double u2_pct,
                                        const PlantInput& extra = {});

// Same, solving for u2 with u1 fixed (the reconfigured loop, eq. (24)).
OperatingPoint SolveOperatingPointForH3WithU2(const PlantParameters& p, double h3_cm, double u1_pct,
                                              const PlantInput& extra = {});

}  // namespace anfis::plant
