#include "operating_point_options.h"

#include <cstdio>

#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"

namespace anfis::cli {

void OperatingPointOptions::Add(CLI::App& cmd) {
  cmd.add_option("--u1", u1_pct, "CV1 command (%)")->check(CLI::Range(0.0, 100.0));
  cmd.add_option("--u2", u2_pct, "CV2 command (%); default 10 with --h3")
      ->check(CLI::Range(0.0, 100.0));
  cmd.add_option("--h3", h3_cm, "tank 3 level to hold (cm)")->check(CLI::Range(0.0, 1000.0));
}

plant::OperatingPoint OperatingPointOptions::Solve(const plant::PlantParameters& p) const {
  if (h3_cm) {
    if (u1_pct && u2_pct) throw Error("--h3", "give at most one of --u1 and --u2 with --h3");
    if (u1_pct) return plant::SolveOperatingPointForH3WithU2(p, *h3_cm, *u1_pct);
    return plant::SolveOperatingPointForH3(p, *h3_cm, u2_pct.value_or(10.0));
  }
  if (!u1_pct) throw Error("--u1", "give --u1 (and optionally --u2), or --h3");
  return plant::SolveSteadyState(p, *u1_pct, u2_pct.value_or(0.0));
}

std::string FormatOperatingPoint(const plant::PlantParameters& p, const plant::OperatingPoint& op) {
  plant::PlantInput in;
  in.cv1_flow_cm3_s = p.k1_cm3_per_pct_s * op.u1_pct;
  in.cv2_flow_cm3_s = p.k2_cm3_per_pct_s * op.u2_pct;
  const plant::TankFlows f = plant::ComputeFlows(p, op.h, in);
  const auto w = [](double v) { return PadLeft(FormatFixedPrintf(v, 4), 8); };
  const auto q = [](double v) { return FormatFixedPrintf(v, 4); };
  return "  h1 = " + w(op.h[0]) + " cm    h2 = " + w(op.h[1]) + " cm    h3 = " + w(op.h[2]) +
         " cm\n  u1 = " + w(op.u1_pct) + " %     u2 = " + w(op.u2_pct) +
         " %\n  q_cv1 = " + q(in.cv1_flow_cm3_s) + "  q12 = " + q(f.q12) + "  q23 = " + q(f.q23) +
         "  q_cv2 = " + q(in.cv2_flow_cm3_s) + "  q3 = " + q(f.q3) + " cm^3/s\n";
}

}  // namespace anfis::cli
