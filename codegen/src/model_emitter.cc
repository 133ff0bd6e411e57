#include "anfis/codegen/model_emitter.h"

#include <cstddef>
#include <string>
#include <vector>

#include "anfis/core/model/model_json.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/version.h"
#include "anfis/runtime/sugeno.h"
#include "anfis/runtime/sugeno_fast.h"
#include "emit_text.h"

namespace anfis::codegen {

namespace {

using internal::CommentBlock;
using internal::Hex64;
using internal::JoinItems;
using internal::JoinNumbers;
using internal::NumberFormat;
using internal::ReciprocalsFit;

// The model as the firmware will hold it (every number rounded to T) must still be one the
// runtime accepts: a width or scale that rounds to 0 in float would make every evaluation
// kInvalidModel, so it is refused here, at generation time.
template <typename T>
bool ValidInScalar(const runtime::SugenoView<double>& v) {
  const std::size_t n = v.num_inputs, num_mfs = runtime::SugenoNumMfs(v);
  const std::size_t num_params = num_mfs * runtime::kMembershipParamStride;
  const std::size_t num_cons = v.num_rules * runtime::SugenoConsequentStride(n);
  auto cast = [](const double* a, std::size_t count) {
    std::vector<T> out(count);
    for (std::size_t k = 0; k < count; ++k) out[k] = static_cast<T>(a[k]);
    return out;
  };
  const std::vector<T> params = cast(v.mf_params, num_params);
  const std::vector<T> offsets = cast(v.input_offsets, n);
  const std::vector<T> scales = cast(v.input_scales, n);
  const std::vector<T> cons = cast(v.consequents, num_cons);
  const runtime::SugenoView<T> t{v.partition,    v.num_inputs,  v.num_rules,
                                 v.mf_counts,    v.mf_kinds,    params.data(),
                                 offsets.data(), scales.data(), cons.data()};
  return runtime::ValidateSugenoView(t) == runtime::SugenoStatus::kOk;
}

// Static footprint of the emitted arrays, kModel and kReciprocals in scalar T (sizeof, this host).
template <typename T>
std::size_t ModelBytes(std::size_t n, std::size_t num_mfs, std::size_t num_cons, bool grid,
                       bool reciprocals) {
  return num_mfs * sizeof(runtime::MembershipKind) +
         (num_mfs * runtime::kMembershipParamStride + 2 * n + num_cons) * sizeof(T) +
         (grid ? n * sizeof(std::size_t) : 0) + sizeof(runtime::SugenoView<T>) +
         (reciprocals ? (n + num_mfs) * sizeof(T) + sizeof(runtime::SugenoReciprocals<T>) : 0);
}

const char* MfKindsText(const runtime::SugenoView<double>& v, std::size_t num_mfs) {
  std::size_t bells = 0;
  for (std::size_t k = 0; k < num_mfs; ++k) {
    bells += v.mf_kinds[k] == runtime::MembershipKind::kGeneralizedBell ? 1 : 0;
  }
  if (bells == 0) return "Gaussian";
  return bells == num_mfs ? "generalized bell" : "Gaussian and generalized bell";
}

// The header comment on what x holds: the inputs (an observer's regressors) in order.
std::string InputsComment(const AnfisModel& m) {
  std::string s;
  const bool observer = m.kind() == ModelKind::kObserver;
  if (observer) {
    s += CommentBlock(
        "An observer (sample time " + NumberFormat(Scalar::kDouble)(m.sample_time_s()) +
        " s) estimating " + m.output() +
        ": x holds its regressors in model input order, each a signal delayed by a lag in "
        "samples; the caller keeps the lag ring and feeds its own previous estimate back as the "
        "\"self\" regressor (no band clamp here, unlike the FDI's ObserverTable).");
  } else {
    s += CommentBlock("A static model of " + m.output() + ": x holds the inputs in this order.");
  }
  for (std::size_t i = 0; i < m.num_inputs(); ++i) {
    const ModelInput& in = m.inputs()[i];
    std::string line = "  x[" + std::to_string(i) + "] " + in.name;
    if (observer) line += " (signal " + in.signal + ", lag " + std::to_string(in.lag) + ")";
    s += CommentBlock(line);
  }
  return s;
}

}  // namespace

EmitSummary EmitModel(const AnfisModel& model, const EmitOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error("emit options", why);
  // The canonical JSON validates the model (Error with the JSON pointer of the first problem)
  // and is what the banner's hash covers.
  const std::string json = ModelToJson(model);
  const NumberFormat fmt(options.scalar);
  const runtime::SugenoView<double> v = model.View();
  const std::size_t n = v.num_inputs, num_mfs = runtime::SugenoNumMfs(v), rules = v.num_rules;
  const std::size_t num_params = num_mfs * runtime::kMembershipParamStride;
  const std::size_t num_cons = rules * runtime::SugenoConsequentStride(n);
  const bool grid = v.partition == runtime::Partition::kGrid;
  const bool is_float = options.scalar == Scalar::kFloat;

  // The fast path's reciprocals, as the interpreter computes them (1.0 / value in double), kept
  // only when every MF is Gaussian and they hold in the scalar too.
  std::vector<double> inv_scales(n), inv_widths(num_mfs);
  const runtime::SugenoReciprocals<double> rec{inv_scales.data(), inv_widths.data()};
  const bool fast = runtime::ComputeSugenoReciprocals(v, inv_scales.data(), inv_widths.data()) &&
                    ReciprocalsFit(v, rec, options.scalar);

  EmitSummary out;
  out.input_hash = "fnv1a64:" + Hex64(Fnv1a64(json));
  out.table_bytes = is_float ? ModelBytes<float>(n, num_mfs, num_cons, grid, fast)
                             : ModelBytes<double>(n, num_mfs, num_cons, grid, fast);
  const std::string header_name = options.file_prefix + "model.h";
  const std::string rt = "::anfis::runtime::";

  std::string h = std::string("// GENERATED by anfis ") + Version() + " from " + out.input_hash +
                  ". DO NOT EDIT.\n";
  h += CommentBlock("The ANFIS model " + model.name() + " as constexpr data for the runtime " +
                    "forward pass, eqs. (10)-(15) (runtime/sugeno.h" +
                    (fast ? ", fast path runtime/sugeno_fast.h" : "") + "): " + std::to_string(n) +
                    " inputs, " + std::to_string(rules) + " rules, " + (grid ? "grid" : "scatter") +
                    " partition, " + std::to_string(num_mfs) + " " + MfKindsText(v, num_mfs) +
                    " MFs. Scalar: " + fmt.type() + ".");
  h += InputsComment(model);
  h += "#pragma once\n\n#include <cstddef>\n\n#include \"anfis/runtime/sugeno.h\"\n";
  if (fast) h += "#include \"anfis/runtime/sugeno_fast.h\"\n";
  h += "\nnamespace " + options.name_space + " {\n\n";
  h += std::string("using Scalar = ") + fmt.type() + ";\n\n";
  h += "inline constexpr std::size_t kNumInputs = " + std::to_string(n) + "u;\n";
  h += "inline constexpr std::size_t kNumRules = " + std::to_string(rules) + "u;\n";
  h += "inline constexpr std::size_t kNumMfs = " + std::to_string(num_mfs) + "u;\n";
  h += "// Scalars of the caller-owned workspace: z, wbar (eq. (13)), scratch.\n";
  h += "inline constexpr std::size_t kWorkspaceSize =\n    " + rt +
       "SugenoWorkspaceSize(kNumInputs, kNumMfs, kNumRules);\n\n";

  std::vector<std::string> kinds;
  for (std::size_t k = 0; k < num_mfs; ++k) {
    kinds.push_back(v.mf_kinds[k] == runtime::MembershipKind::kGaussian
                        ? rt + "MembershipKind::kGaussian"
                        : rt + "MembershipKind::kGeneralizedBell");
  }
  h += "// MFs input by input (scatter: MF i * kNumRules + r is rule r's on input i); parameters\n"
       "// c, sigma or a, b (0 for a Gaussian) in the scaled input z = (x - offset) / scale.\n";
  h += "inline constexpr " + rt + "MembershipKind kMfKinds[" + std::to_string(num_mfs) + "] = {" +
       JoinItems(kinds, 2) + "};\n";
  h += "inline constexpr Scalar kMfParams[" + std::to_string(num_params) + "] = {" +
       JoinNumbers(v.mf_params, num_params, fmt, 3) + "};\n";
  h += "inline constexpr Scalar kOffsets[" + std::to_string(n) + "] = {" +
       JoinNumbers(v.input_offsets, n, fmt, 4) + "};\n";
  h += "inline constexpr Scalar kScales[" + std::to_string(n) + "] = {" +
       JoinNumbers(v.input_scales, n, fmt, 4) + "};\n";
  h += "// Eq. (14), one row per rule: p_0 ... p_{n-1} (on z), q.\n";
  h += "inline constexpr Scalar kConsequents[" + std::to_string(num_cons) + "] = {" +
       JoinNumbers(v.consequents, num_cons, fmt, static_cast<int>(n + 1)) + "};\n";
  std::string mf_counts = "nullptr";
  if (grid) {
    std::vector<std::string> counts;
    for (std::size_t i = 0; i < n; ++i) counts.push_back(std::to_string(v.mf_counts[i]) + "u");
    h += "inline constexpr std::size_t kMfCounts[" + std::to_string(n) + "] = {" +
         JoinItems(counts, 8) + "};\n";
    mf_counts = "kMfCounts";
  }
  h += "inline constexpr " + rt + "SugenoView<Scalar> kModel = {\n    " + rt +
       "Partition::" + (grid ? "kGrid" : "kScatter") + ", kNumInputs, kNumRules, " + mf_counts +
       ", kMfKinds, kMfParams,\n    kOffsets, kScales, kConsequents};\n\n";
  if (fast) {
    h += "// 1 / scale and 1 / sigma: the fast path (runtime/sugeno_fast.h).\n";
    h += "inline constexpr Scalar kInvScales[" + std::to_string(n) + "] = {" +
         JoinNumbers(inv_scales.data(), n, fmt, 4) + "};\n";
    h += "inline constexpr Scalar kInvWidths[" + std::to_string(num_mfs) + "] = {" +
         JoinNumbers(inv_widths.data(), num_mfs, fmt, 4) + "};\n";
    h += "inline constexpr " + rt +
         "SugenoReciprocals<Scalar> kReciprocals = {\n    kInvScales, kInvWidths};\n";
    h += "inline constexpr bool kFastPath = true;\n\n";
  } else {
    h += "// No fast path: a bell MF, or a reciprocal that does not hold in the scalar.\n";
    h += "inline constexpr bool kFastPath = false;\n\n";
  }

  h += "// Eqs. (10)-(15): writes y (eq. (15)) and returns kOk, or returns another status and "
       "leaves\n// *y as it was. x: kNumInputs values in input order, in the inputs' units; "
       "workspace:\n// kWorkspaceSize scalars owned by the caller (z and wbar afterwards).\n";
  h += "inline " + rt +
       "SugenoStatus Evaluate(const Scalar* x, Scalar* workspace, Scalar* y) {\n  return " + rt +
       (fast ? "SugenoEvaluateFast(kModel, kReciprocals, x, workspace, y);\n}\n"
             : "SugenoEvaluate(kModel, x, workspace, y);\n}\n");
  h += "// The same with the workspace on the stack (kWorkspaceSize scalars).\n";
  h += "inline " + rt +
       "SugenoStatus Evaluate(const Scalar* x, Scalar* y) {\n  Scalar workspace[kWorkspaceSize];\n"
       "  return Evaluate(x, workspace, y);\n}\n";
  h +=
      "// The runtime's own check of the tables (and of the reciprocals the fast path relies on):\n"
      "// call once at start-up.\n";
  h += "inline bool TablesAreValid() {\n  return " + rt + "ValidateSugenoView(kModel) == " + rt +
       "SugenoStatus::kOk" +
       (fast ? " &&\n         " + rt +
                   "SugenoReciprocalsMatch(kModel, "
                   "kReciprocals);\n}\n\n"
             : ";\n}\n\n");
  h += "}  // namespace " + options.name_space + "\n";
  // Every number printed is finite in the scalar (NumberFormat threw otherwise); the model made
  // of them must also be valid.
  if (!(is_float ? ValidInScalar<float>(v) : ValidInScalar<double>(v))) {
    throw Error(is_float ? "emit --scalar float" : "emit",
                "the model rounded to the scalar is not a valid model (a width, slope or scale "
                "rounds to 0)");
  }
  out.files.push_back({header_name, h});
  return out;
}

}  // namespace anfis::codegen
