// anfis emit --models <dir> --fdi <fdi.json> --out <dir>: constexpr tables of the six observers
// and the FDI configuration plus a thin instantiation of runtime::FdiSystem (codegen/emitter.h).
// anfis emit --model <m.json> --out <dir>: one model (static, e.g. `anfis import x.fis`, or an
// observer) as <prefix>model.h, constexpr tables and an inline Evaluate (codegen/model_emitter.h).
// --c-interface (FDI only): also the C interface over the FDI (codegen/c_interface.h).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>

#include "anfis/codegen/c_interface.h"
#include "anfis/codegen/emitter.h"
#include "anfis/codegen/model_emitter.h"
#include "anfis/core/fdi/fdi_config.h"
#include "anfis/core/fdi/fdi_observers.h"
#include "anfis/core/model/model_json.h"
#include "anfis/core/util/error.h"
#include "emit_command.h"

namespace anfis::cli {
namespace {

struct EmitArgs {
  std::string model;  // one model instead of the FDI (--model)
  bool namespace_given = false;
  std::string models = "models/observers";
  std::string fdi = "models/fdi.json";
  std::string out;
  std::string scalar = "double";
  codegen::EmitOptions options;
  bool quiet = false;
  bool c_interface = false;
};

void Run(const EmitArgs& a) {
  codegen::EmitOptions options = a.options;
  options.scalar = a.scalar == "float" ? codegen::Scalar::kFloat : codegen::Scalar::kDouble;
  std::string why;
  if (!a.model.empty() && !a.namespace_given) options.name_space = "anfis_model";
  if (!options.IsValid(&why)) throw Error("anfis emit", why);
  if (!a.model.empty()) {
    const AnfisModel m = LoadModel(a.model);
    codegen::EmitSummary sum;
    try {
      sum = codegen::EmitModel(m, options);
    } catch (const Error& e) {
      // Name the model file: "m.json: emit --scalar float: the value 1e+300 is not ...".
      throw Error(e.where().empty() ? a.model : a.model + ": " + e.where(), e.what_only());
    }
    codegen::WriteEmitted(sum, a.out);
    if (!a.quiet) std::printf("%s -> %s\n", sum.BriefReport().c_str(), a.out.c_str());
    return;
  }
  const FdiConfig config = LoadFdiConfig(a.fdi);
  const FdiObserverSet set =
      FdiObserverSet::Load(a.models, config.sample_time_s, config.band_min_cm, config.band_max_cm);
  codegen::EmitSummary sum = codegen::EmitFdi(set, config, options);
  if (a.c_interface) {
    for (codegen::EmittedFile& f : codegen::EmitCInterface(sum, config, options)) {
      sum.files.push_back(std::move(f));
    }
  }
  codegen::WriteEmitted(sum, a.out);
  if (!a.quiet) std::printf("%s -> %s\n", sum.BriefReport().c_str(), a.out.c_str());
}

}  // namespace

void RegisterEmit(CLI::App& app) {
  auto args = std::make_shared<EmitArgs>();
  CLI::App* cmd = app.add_subcommand(
      "emit",
      "generate firmware C++ (constexpr tables + runtime instantiation) for the FDI, or for one "
      "model with --model");
  CLI::Option* model =
      cmd->add_option("--model", args->model,
                      "one model (anfis.model/1, static or observer) -> <prefix>model.h, "
                      "instead of the FDI");
  CLI::Option* models =
      cmd->add_option("--models", args->models, "folder with x12.json ... x32.json")
          ->capture_default_str();
  CLI::Option* fdi =
      cmd->add_option("--fdi", args->fdi, "FDI configuration (anfis.fdi/1)")->capture_default_str();
  cmd->add_option("--out", args->out, "output folder")->required();
  cmd->add_option("--scalar", args->scalar, "floating-point type of the firmware")
      ->check(CLI::IsMember({"double", "float"}))
      ->capture_default_str();
  CLI::Option* name_space =
      cmd->add_option("--namespace", args->options.name_space,
                      "C++ namespace of the generated code (--model: default anfis_model)")
          ->capture_default_str();
  cmd->add_option("--prefix", args->options.file_prefix, "prefix of the generated file names");
  CLI::Option* include_prefix =
      cmd->add_option("--include-prefix", args->options.include_prefix,
                      "path the .cc uses to include the generated header (not with --model)");
  // --model writes one header: the FDI's inputs and its .cc's include path mean nothing there.
  CLI::Option* c_interface = cmd->add_flag(
      "--c-interface", args->c_interface,
      "also write the C interface (<prefix>fdi_c.h, <prefix>fdi_c.cc; not with --model)");
  model->excludes(models)->excludes(fdi)->excludes(include_prefix)->excludes(c_interface);
  cmd->add_flag("-q,--quiet", args->quiet, "print nothing on success");
  cmd->callback([args, name_space]() {
    args->namespace_given = name_space->count() > 0;
    Run(*args);
  });
}

}  // namespace anfis::cli
