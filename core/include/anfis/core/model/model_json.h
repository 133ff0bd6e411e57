// The ANFIS model file: JSON with schema "anfis.model/1" (docs/model-format.md).
//
// Loading validates every field and throws anfis::Error naming the file and the JSON pointer of
// the first problem ("m.json: /rules/3/mfs/1/sigma", "must be > 0, found 0"), or file:line:column
// for a syntax error; unknown keys are rejected. Saving validates first, then writes atomically
// (a failed save leaves an existing file untouched) and deterministically: a fixed key order and
// doubles in their shortest round-trip form, so that saving a loaded model reproduces the file
// byte for byte.
#pragma once

#include <string>

#include "anfis/core/model/anfis_model.h"

namespace anfis {

inline constexpr char kModelSchema[] = "anfis.model/1";

// Parses model JSON text; `source` names it in errors (usually the path).
AnfisModel ParseModelJson(const std::string& text, const std::string& source);
// Reads and parses a model file.
AnfisModel LoadModel(const std::string& path);

// The file form of a valid model (throws Error(path-in-model, what) if it is not valid).
std::string ModelToJson(const AnfisModel& model);
// Validates, serialises and writes atomically; on any failure `path` is left as it was.
void SaveModel(const AnfisModel& model, const std::string& path);

}  // namespace anfis
