#include "anfis/plant/plant_parameters.h"

#include <cmath>

#include "anfis/core/util/error.h"
#include "anfis/core/util/json_cursor.h"

namespace anfis::plant {

bool PlantParameters::IsValid(std::string* error) const {
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  for (int i = 0; i < 3; ++i) {
    if (!positive(tank_area_cm2[i])) return fail("tank_area_cm2 must be > 0");
    if (!(std::isfinite(drain_area_cm2[i]) && drain_area_cm2[i] >= 0))
      return fail("drain_area_cm2 must be >= 0");
    if (!(std::isfinite(drain_ratio[i]) && drain_ratio[i] >= 0 && drain_ratio[i] <= 1))
      return fail("drain_ratio must be in [0, 1]");
  }
  if (!positive(tank_height_cm)) return fail("tank_height_cm must be > 0");
  if (!positive(a12_cm2) || !positive(a23_cm2) || !positive(a3_cm2))
    return fail("pipe areas must be > 0");
  for (double b : {beta12, beta23, beta3}) {
    if (!(positive(b) && b <= 1)) return fail("valve ratios must be in (0, 1]");
  }
  if (!positive(k1_cm3_per_pct_s) || !positive(k2_cm3_per_pct_s))
    return fail("valve gains must be > 0");
  if (!positive(gravity_cm_s2)) return fail("gravity_cm_s2 must be > 0");
  return true;
}

namespace {
std::array<double, 3> Triple(const JsonCursor& j) {
  const std::vector<double> v = j.NumberArray(3);
  return {v[0], v[1], v[2]};
}
}  // namespace

PlantParameters ParsePlantParameters(const JsonCursor& j) {
  j.RejectUnknownKeys({"schema", "description", "tank_area_cm2", "tank_height_cm", "a12_cm2",
                       "a23_cm2", "a3_cm2", "beta12", "beta23", "beta3", "k1_cm3_per_pct_s",
                       "k2_cm3_per_pct_s", "gravity_cm_s2", "drain_area_cm2", "drain_ratio"});
  if (j.Has("schema") && j["schema"].String() != "anfis.plant/1") {
    j["schema"].Fail("unsupported schema (expected \"anfis.plant/1\")");
  }
  PlantParameters p;
  p.tank_area_cm2 = Triple(j["tank_area_cm2"]);
  for (size_t i = 0; i < 3; ++i) j["tank_area_cm2"][i].PositiveNumber();
  p.tank_height_cm = j["tank_height_cm"].PositiveNumber();
  p.a12_cm2 = j["a12_cm2"].PositiveNumber();
  p.a23_cm2 = j["a23_cm2"].PositiveNumber();
  p.a3_cm2 = j["a3_cm2"].PositiveNumber();
  p.beta12 = j["beta12"].NumberInRange(1e-9, 1.0);
  p.beta23 = j["beta23"].NumberInRange(1e-9, 1.0);
  p.beta3 = j["beta3"].NumberInRange(1e-9, 1.0);
  p.k1_cm3_per_pct_s = j["k1_cm3_per_pct_s"].PositiveNumber();
  p.k2_cm3_per_pct_s = j["k2_cm3_per_pct_s"].PositiveNumber();
  p.gravity_cm_s2 = j["gravity_cm_s2"].PositiveNumber();
  if (j.Has("drain_area_cm2")) {
    p.drain_area_cm2 = Triple(j["drain_area_cm2"]);
    for (size_t i = 0; i < 3; ++i) j["drain_area_cm2"][i].NonNegativeNumber();
  }
  if (j.Has("drain_ratio")) {
    p.drain_ratio = Triple(j["drain_ratio"]);
    for (size_t i = 0; i < 3; ++i) j["drain_ratio"][i].NumberInRange(0.0, 1.0);
  }
  std::string error;
  if (!p.IsValid(&error)) j.Fail(error);
  return p;
}

PlantParameters LoadPlantParameters(const std::string& path) {
  return ParsePlantParameters(JsonCursor::ParseFile(path));
}

nlohmann::ordered_json PlantParametersToJson(const PlantParameters& p) {
  nlohmann::ordered_json j;
  j["schema"] = "anfis.plant/1";
  j["tank_area_cm2"] = p.tank_area_cm2;
  j["tank_height_cm"] = p.tank_height_cm;
  j["a12_cm2"] = p.a12_cm2;
  j["a23_cm2"] = p.a23_cm2;
  j["a3_cm2"] = p.a3_cm2;
  j["beta12"] = p.beta12;
  j["beta23"] = p.beta23;
  j["beta3"] = p.beta3;
  j["k1_cm3_per_pct_s"] = p.k1_cm3_per_pct_s;
  j["k2_cm3_per_pct_s"] = p.k2_cm3_per_pct_s;
  j["gravity_cm_s2"] = p.gravity_cm_s2;
  j["drain_area_cm2"] = p.drain_area_cm2;
  j["drain_ratio"] = p.drain_ratio;
  return j;
}

}  // namespace anfis::plant
