#include "anfis/validation/noise_bound.h"

#include <algorithm>
#include <cmath>

#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"

namespace anfis::validation {

double OneSidedQuantile(double alpha) {
  if (!(alpha > 0 && alpha <= 0.5)) {
    throw Error("noise bound",
                "the false-alarm probability " + FormatShortest(alpha) + " is outside (0, 0.5]");
  }
  // P(N > z) = erfc(z / sqrt(2)) / 2 falls with z: bisection to the last bit.
  double lo = 0, hi = 40;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (0.5 * std::erfc(mid / std::sqrt(2.0)) > alpha) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

double ReadingSigmaCm(const plant::Scenario& s, int sensor) {
  const plant::SensorOptions& o = s.sim.sensors[static_cast<std::size_t>(sensor)];
  double var = o.noise_std_cm * o.noise_std_cm;
  if (o.quantize) {
    const double q = o.span_cm / (std::ldexp(1.0, o.adc_bits) - 1.0);
    var += q * q / 12.0;
  }
  return std::sqrt(var);
}

double NoiseLimitedDelay(const plant::Scenario& s, const std::vector<std::array<double, 3>>& faulty,
                         const std::vector<std::array<double, 3>>& twin, double alpha) {
  const double z = OneSidedQuantile(alpha);
  double threshold[3];
  for (int i = 0; i < 3; ++i) threshold[i] = z * ReadingSigmaCm(s, i);
  const std::size_t n = std::min(faulty.size(), twin.size());
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t i = 0; i < 3; ++i) {
      const double d = std::fabs(faulty[k][i] - twin[k][i]);
      if (threshold[i] > 0 ? d >= threshold[i] : d > 0) {
        return static_cast<double>(k) * s.sim.sample_time_s;
      }
    }
  }
  return -1;
}

}  // namespace anfis::validation
