// Physical parameters of the three-tank interacting level process (paper Table 1, eq. (1)).
//
// Units: areas in cm^2, levels in cm, flows in cm^3/s, valve commands in %, gravity in cm/s^2.
// Loaded from a JSON parameter file (models/plant/ttilp.json) with every field validated; the
// default set keeps Table 1's geometry and valve ratios with a self-consistent valve gain
// (k1 = k2 = 1.362 cm^3/(%.s); README "The paper's numbers are not self-consistent").
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>

namespace anfis {
class JsonCursor;
}

namespace anfis::plant {

struct PlantParameters {
  std::array<double, 3> tank_area_cm2{615.7522, 615.7522, 615.7522};  // A1, A2, A3
  double tank_height_cm = 60.0;     // levels are clamped to [0, height]; above it the tank spills
  double a12_cm2 = 1.2272;          // pipe T1-T2 (through V12)
  double a23_cm2 = 1.2272;          // pipe T2-T3 (through V23)
  double a3_cm2 = 1.2272;           // outlet of T3 (through V3)
  double beta12 = 0.9;              // valve ratio of V12
  double beta23 = 0.8;              // valve ratio of V23
  double beta3 = 0.3;               // valve ratio of V3
  double k1_cm3_per_pct_s = 1.362;  // CV1 flow per % opening (into T1)
  double k2_cm3_per_pct_s = 1.362;  // CV2 flow per % opening (into T3)
  double gravity_cm_s2 = 981.0;
  // Solenoid drain valves V5-V7 (disturbances): outflow beta * a * sqrt(2 g h) when open.
  std::array<double, 3> drain_area_cm2{1.2272, 1.2272, 1.2272};
  std::array<double, 3> drain_ratio{0.1, 0.1, 0.1};

  // True when every field is finite and physically meaningful; otherwise says which is not.
  bool IsValid(std::string* error) const;
};

// Reads and validates a parameter object; errors name the JSON path.
PlantParameters ParsePlantParameters(const JsonCursor& json);
PlantParameters LoadPlantParameters(const std::string& path);
nlohmann::ordered_json PlantParametersToJson(const PlantParameters& p);

// The shipped default parameter file, relative to the repository root.
inline constexpr const char* kDefaultPlantFile = "models/plant/ttilp.json";

}  // namespace anfis::plant
