// Single-model code generation (issue 5 section 3): one ANFIS model (static, e.g. imported from a
// MATLAB .fis, or an observer) as firmware C++17 data plus a thin call of the runtime forward
// pass, eqs. (10)-(15). Data, not algorithms (STYLE.md): the output holds constexpr tables in the
// layout of runtime/sugeno.h and an `inline Evaluate` that calls runtime::SugenoEvaluate, or
// runtime::SugenoEvaluateFast (runtime/sugeno_fast.h) when every MF is Gaussian and the
// reciprocals 1 / scale and 1 / sigma hold in the chosen scalar (the check the FDI emitter makes).
//
// One file, <prefix>model.h, in namespace options.name_space:
//   using Scalar                        the chosen floating-point type
//   kNumInputs, kNumRules, kNumMfs,     the sizes; the workspace is SugenoWorkspaceSize scalars
//   kWorkspaceSize
//   kMfKinds, kMfParams, kOffsets,      the arrays of runtime::SugenoView (kMfCounts for a grid)
//   kScales, kConsequents, kModel
//   kInvScales, kInvWidths,             the fast path's reciprocals, only when kFastPath
//   kReciprocals, kFastPath
//   Evaluate(x, workspace, y)           status + y (eq. (15)); x[kNumInputs] in the model's input
//                                       order and units, workspace[kWorkspaceSize] caller-owned
//   Evaluate(x, y)                      the same with a workspace on the stack
//   TablesAreValid()                    the runtime's own checks of the tables (start-up check)
// For an observer the inputs are the regressors in model input order (their names, signals and
// lags are listed in the header comment); the caller keeps the lag ring and feeds its previous
// estimate back as the "self" regressor. The FDI's band clamp (ObserverTable) is not part of it.
//
// Determinism as emitter.h: no timestamp, no path, every number with max_digits10 digits of the
// scalar (a value a float cannot hold is an Error), banner with the tool version and the FNV-1a 64
// hash of the canonical model JSON (ModelToJson), model text in comments made safe.
#pragma once

#include "anfis/codegen/emitter.h"
#include "anfis/core/model/anfis_model.h"

namespace anfis::codegen {

// Generates <prefix>model.h in memory (options.include_prefix is not used: one header). Throws
// Error when the options or the model are invalid, or when a value does not fit the scalar.
// EmitSummary::table_bytes is the sizeof of every emitted array and of kModel (and kReciprocals).
EmitSummary EmitModel(const AnfisModel& model, const EmitOptions& options = {});

}  // namespace anfis::codegen
