#include "anfis/validation/fault_free_day.h"

#include <cmath>

#include "anfis/core/util/error.h"
#include "anfis/core/util/random.h"

namespace anfis::validation {

namespace {

// Independent streams of one seed: changing how many disturbances a day has never moves its set
// points, and the sensor noise is independent of both.
constexpr std::uint64_t kNoiseStream = 0;
constexpr std::uint64_t kSetPointStream = 1;
constexpr std::uint64_t kDisturbanceStream = 2;

bool MinuteRangeValid(int lo, int hi) { return lo >= 1 && lo <= hi && hi <= 24 * 60; }

double Minutes(Random* rng, int lo, int hi) {
  return 60.0 * static_cast<double>(rng->UniformInt(lo, hi));
}

}  // namespace

bool RandomDayOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& what) {
    if (error != nullptr) *error = what;
    return false;
  };
  if (!(std::isfinite(duration_s) && duration_s > 0)) return fail("duration_s must be > 0");
  if (!(std::isfinite(end_margin_s) && end_margin_s >= 0 && end_margin_s < duration_s)) {
    return fail("end_margin_s must be in [0, duration_s)");
  }
  if (!(std::isfinite(first_set_point_cm) && first_set_point_cm > 0)) {
    return fail("first_set_point_cm must be > 0");
  }
  if (!(set_point_min_cm >= 1 && set_point_min_cm <= set_point_max_cm)) {
    return fail("set points need 1 <= set_point_min_cm <= set_point_max_cm");
  }
  if (!MinuteRangeValid(set_point_every_lo_min, set_point_every_hi_min)) {
    return fail("set point interval needs 1 <= lo <= hi <= 1440 min");
  }
  if (!(std::isfinite(first_disturbance_after_s) && first_disturbance_after_s >= 0)) {
    return fail("first_disturbance_after_s must be >= 0");
  }
  if (!MinuteRangeValid(disturbance_gap_lo_min, disturbance_gap_hi_min)) {
    return fail("disturbance gap needs 1 <= lo <= hi <= 1440 min");
  }
  if (!MinuteRangeValid(disturbance_length_lo_min, disturbance_length_hi_min)) {
    return fail("disturbance length needs 1 <= lo <= hi <= 1440 min");
  }
  if (inflow_levels_cm3_s.empty()) return fail("inflow_levels_cm3_s must not be empty");
  for (double q : inflow_levels_cm3_s) {
    if (!(std::isfinite(q) && q > 0)) return fail("inflow levels must be > 0 cm^3/s");
  }
  return true;
}

std::string RandomDayName(std::uint64_t seed) { return "random-day-" + std::to_string(seed); }

plant::Scenario RandomFaultFreeDay(const plant::Scenario& base, const RandomDayOptions& options,
                                   std::uint64_t seed) {
  std::string why;
  if (!options.IsValid(&why)) throw Error("RandomDayOptions", why);
  plant::Scenario s = base;
  s.name = RandomDayName(seed);
  s.description = "Random fault-free day, seed " + std::to_string(seed) + ", on the rig of " +
                  base.name + " (validation/fault_free_day.h).";
  s.source.clear();
  s.duration_s = options.duration_s;
  s.sim.seed = Random::Derive(seed, kNoiseStream);
  s.control.set_points = {{0.0, options.first_set_point_cm}};
  s.events.clear();
  // Checked before drawing: the loops below are bounded by a duration the scenario accepts.
  if (!s.IsValid(&why)) throw Error(s.name, why);
  const double last_s = options.duration_s - options.end_margin_s;

  Random set_points(Random::Derive(seed, kSetPointStream));
  for (double t = 0;;) {
    t += Minutes(&set_points, options.set_point_every_lo_min, options.set_point_every_hi_min);
    if (t > last_s) break;
    const double h3_cm = static_cast<double>(
        set_points.UniformInt(options.set_point_min_cm, options.set_point_max_cm));
    s.control.set_points.push_back({t, h3_cm});
  }

  Random disturbances(Random::Derive(seed, kDisturbanceStream));
  const auto levels = static_cast<std::int64_t>(options.inflow_levels_cm3_s.size());
  for (double cursor = options.first_disturbance_after_s;;) {
    const double start = cursor + Minutes(&disturbances, options.disturbance_gap_lo_min,
                                          options.disturbance_gap_hi_min);
    const double end = start + Minutes(&disturbances, options.disturbance_length_lo_min,
                                       options.disturbance_length_hi_min);
    if (end > last_s) break;
    plant::ScenarioEvent on;
    on.t_s = start;
    on.index = static_cast<int>(disturbances.UniformInt(0, 2));
    plant::ScenarioEvent off = on;
    off.t_s = end;
    if (disturbances.UniformInt(0, 1) == 0) {
      on.type = off.type = plant::EventType::kInflow;
      on.q_cm3_s = options.inflow_levels_cm3_s[static_cast<std::size_t>(
          disturbances.UniformInt(0, levels - 1))];
      off.q_cm3_s = 0;
    } else {
      on.type = off.type = plant::EventType::kDrain;
      on.on = true;
      off.on = false;
    }
    s.events.push_back(on);
    s.events.push_back(off);
    cursor = end;
  }
  if (!s.IsValid(&why)) throw Error(s.name, why);
  return s;
}

}  // namespace anfis::validation
