// anfis linearize: eqs. (2)-(4) about an operating point: A, B (u1, u2, affine), C and the time
// constants, optionally with the state-feedback design there.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "anfis/core/util/json_cursor.h"
#include "anfis/core/util/number_format.h"
#include "anfis/plant/control_design.h"
#include "anfis/plant/plant_parameters.h"
#include "command.h"
#include "operating_point_options.h"

namespace anfis::cli {

namespace {

std::string FormatMatrix(const char* name, const Eigen::Matrix3d& m) {
  std::string out;
  const auto e = [](double v) { return PadLeft(FormatScientific(v, 6), 13); };
  for (int r = 0; r < 3; ++r) {
    out += std::string("  ") + (r == 1 ? name : " ") + (r == 1 ? " =" : "  ") + " [ " + e(m(r, 0)) +
           " " + e(m(r, 1)) + " " + e(m(r, 2)) + " ]\n";
  }
  return out;
}

nlohmann::ordered_json MatrixJson(const Eigen::Matrix3d& m) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (int r = 0; r < 3; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2)});
  return rows;
}

}  // namespace

void RegisterLinearize(CLI::App& app) {
  struct Args {
    PlantOption plant;
    OperatingPointOptions op;
    bool json = false;
    bool design = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("linearize", "linearise eq. (1) about an operating point");
  args->plant.Add(*cmd);
  args->op.Add(*cmd);
  cmd->add_flag("--json", args->json, "print JSON instead of text");
  cmd->add_flag("--design", args->design,
                "also design the u1 state feedback with integral action there (default poles)");
  cmd->callback([args] {
    const plant::PlantParameters p = plant::LoadPlantParameters(args->plant.path);
    const plant::OperatingPoint op = args->op.Solve(p);
    const plant::LinearModel m = plant::Linearize(p, op);
    plant::ControlDesignSummary design;
    if (args->design) plant::DesignStateFeedback(m, plant::ControlDesignOptions{}, &design);
    if (args->json) {
      nlohmann::ordered_json j;
      j["operating_point"] = {{"h_cm", op.h}, {"u1_pct", op.u1_pct}, {"u2_pct", op.u2_pct}};
      j["A"] = MatrixJson(m.A);
      j["B"] = MatrixJson(m.B);
      j["C"] = MatrixJson(m.C);
      j["time_constants_s"] = {
          {"T12", m.T12}, {"T12p", m.T12p}, {"T23", m.T23}, {"T23p", m.T23p}, {"T3", m.T3}};
      if (args->design) {
        j["gains"] = {{"K", {design.gains.k[0], design.gains.k[1], design.gains.k[2]}},
                      {"K_I", design.gains.k_i}};
      }
      std::fputs(DumpJson(j).c_str(), stdout);
      return;
    }
    std::printf("operating point (%s)\n%s\n", args->plant.path.c_str(),
                FormatOperatingPoint(p, op).c_str());
    std::printf("eqs. (2)-(4): dX/dt = A X + B U, U = [u1 u2 1], Y = C X\n");
    std::printf("%s\n%s\n%s\n", FormatMatrix("A", m.A).c_str(), FormatMatrix("B", m.B).c_str(),
                FormatMatrix("C", m.C).c_str());
    const auto t = [](double v) { return FormatFixedPrintf(v, 3); };
    std::printf("time constants: T12 = %s s  T12' = %s s  T23 = %s s  T23' = %s s  T3 = %s s\n",
                t(m.T12).c_str(), t(m.T12p).c_str(), t(m.T23).c_str(), t(m.T23p).c_str(),
                t(m.T3).c_str());
    if (args->design) std::printf("\n%s\n", design.BriefReport().c_str());
  });
}

}  // namespace anfis::cli
