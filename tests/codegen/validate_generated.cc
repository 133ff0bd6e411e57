// The closed-loop validation (validation/fdi_validation.h, the spec `anfis validate` runs) with the
// GENERATED FDI in the loop instead of the interpreter: the code `anfis emit` wrote from
// models/observers and models/fdi.json, compiled as firmware compiles it
// (cmake/AnfisGenerated.cmake), in double or in float. Every pass criterion of the spec applies to
// it as it is.
//
//   codegen_validate_generated <spec.json> double|float
//
// The spec must name the models and configuration the code was generated from (the defaults);
// exit 0 when every criterion passes, 1 when one fails, 2 on bad arguments or input.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <string>

#include "anfis/core/util/error.h"
#include "anfis/validation/fdi_loop.h"
#include "anfis/validation/fdi_validation.h"
#include "fdi_tables.h"        // namespace anfis_fdi (double)
#include "float_fdi_tables.h"  // namespace anfis_fdi_float

namespace {

template <typename Fdi, typename T>
class GeneratedFactory : public anfis::validation::LoopFdiFactory {
 public:
  explicit GeneratedFactory(const anfis::runtime::FdiTables<T>& tables) : tables_(tables) {}
  std::unique_ptr<anfis::validation::LoopFdi> Make(bool reconfigure) const override {
    return std::make_unique<anfis::validation::OwnedFdiInLoop<Fdi, T>>(
        anfis::validation::WithReconfiguration(tables_, reconfigure));
  }

 private:
  const anfis::runtime::FdiTables<T>& tables_;
};

bool SamePath(const std::string& a, const std::string& b) {
  return std::filesystem::path(a).lexically_normal() == std::filesystem::path(b).lexically_normal();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 || (std::string(argv[2]) != "double" && std::string(argv[2]) != "float")) {
    std::fprintf(stderr, "usage: %s <validation spec> double|float\n", argv[0]);
    return 2;
  }
  const std::string scalar = argv[2];
  try {
    const anfis::validation::ValidationSpec spec = anfis::validation::LoadValidationSpec(argv[1]);
    if (!SamePath(spec.models_dir, "models/observers") ||
        !SamePath(spec.fdi_path, "models/fdi.json")) {
      std::fprintf(stderr,
                   "error: %s: names models \"%s\" and FDI \"%s\"; the generated code was built "
                   "from models/observers and models/fdi.json\n",
                   argv[1], spec.models_dir.c_str(), spec.fdi_path.c_str());
      return 2;
    }
    anfis::validation::ValidationSummary summary;
    if (scalar == "double") {
      GeneratedFactory<anfis_fdi::Fdi, double> factory(anfis_fdi::kFdiTables);
      summary = anfis::validation::RunValidation(spec, factory);
    } else {
      GeneratedFactory<anfis_fdi_float::Fdi, float> factory(anfis_fdi_float::kFdiTables);
      summary = anfis::validation::RunValidation(spec, factory);
    }
    std::printf("FDI closed-loop validation with the generated %s code: %s\n\n%s\n", scalar.c_str(),
                argv[1], summary.Table().c_str());
    for (const std::string& line : summary.FailureLines()) std::printf("%s\n", line.c_str());
    std::printf("%s: %d failure(s)\n", summary.passed ? "passed" : "FAILED", summary.failures);
    return summary.passed ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
