// anfis steady-state: the operating point of eq. (1) for given valve commands or a tank 3 level.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "anfis/core/util/json_cursor.h"
#include "anfis/plant/plant_parameters.h"
#include "anfis/plant/three_tank_model.h"
#include "command.h"
#include "operating_point_options.h"

namespace anfis::cli {

void RegisterSteadyState(CLI::App& app) {
  struct Args {
    PlantOption plant;
    OperatingPointOptions op;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("steady-state", "solve eq. (1) for a steady state");
  args->plant.Add(*cmd);
  args->op.Add(*cmd);
  cmd->add_flag("--json", args->json, "print JSON instead of text");
  cmd->callback([args] {
    const plant::PlantParameters p = plant::LoadPlantParameters(args->plant.path);
    const plant::OperatingPoint op = args->op.Solve(p);
    if (args->json) {
      nlohmann::ordered_json j;
      j["h_cm"] = op.h;
      j["u1_pct"] = op.u1_pct;
      j["u2_pct"] = op.u2_pct;
      std::fputs(DumpJson(j).c_str(), stdout);
      return;
    }
    std::printf("steady state (%s)\n%s", args->plant.path.c_str(),
                FormatOperatingPoint(p, op).c_str());
  });
}

}  // namespace anfis::cli
