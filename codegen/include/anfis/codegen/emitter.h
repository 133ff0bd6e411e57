// The code generator (issue 4 section 2): the six trained observers and the FDI configuration as
// C++17 data for the firmware. Data, not algorithms (STYLE.md, OSQP's codegen): the output holds
// constexpr parameter tables, the runtime::FdiParameters of models/fdi.json, and a thin
// instantiation of the runtime/ templates (runtime::FdiSystem over a capacity fitted to these
// observers). All logic stays in runtime/, where it is tested.
//
// Files, named <prefix><name>:
//   fdi_tables.h  the tables, `kFdiTables`, `Capacity`, `kRewindSamples` and `using Fdi = ...`;
//                 each observer table names its x_ij (state, sensor, 1-based) and, when the
//                 interpreter's table has them and they hold in the scalar, the reciprocals of the
//                 fast path (k<X>InvScales, k<X>InvWidths: runtime/sugeno_fast.h)
//   fdi.cc        the explicit instantiation of the FdiSystem that the header declares `extern
//                 template`: a firmware build compiles the whole runtime once, in this file, with
//                 its own flags (cmake/AnfisGenerated.cmake: -Werror -fno-exceptions -fno-rtti),
//                 and every user of the header links it
// Determinism: the text depends only on the models, the configuration and the options: no
// timestamp, no path of this machine; every number printed with max_digits10 digits of the
// chosen scalar, so it round-trips exactly (a value a float cannot hold is an error, not "inf").
// The banner names the tool version and a FNV-1a 64 hash of the canonical JSON of the inputs; text
// taken from the inputs into comments (descriptions, input names) loses control characters and
// backslashes, so it cannot end a comment early. Golden copies: tests/golden/ (update.sh).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "anfis/core/fdi/fdi_config.h"
#include "anfis/core/fdi/fdi_observers.h"

namespace anfis::codegen {

enum class Scalar { kDouble, kFloat };

struct EmitOptions {
  Scalar scalar = Scalar::kDouble;       // the firmware's floating-point type
  std::string name_space = "anfis_fdi";  // C++ namespace of the generated code (may be nested a::b)
  std::string file_prefix;               // prepended to every file name
  std::string include_prefix;            // how fdi.cc includes the header ("" = same folder)

  // Namespace: "::"-separated identifiers, none a keyword or reserved (leading '_', "__"), not
  // std and not anfis::runtime itself. Prefix: letters, digits, '_', '-', '.'. Include prefix: a
  // relative path without quotes, backslashes or control characters.
  bool IsValid(std::string* error) const;
};

struct EmittedFile {
  std::string name;  // e.g. "fdi_tables.h" with the prefix
  std::string contents;
};

// The observers' storage the emitter fitted (fdi_tables.h: `Capacity`, runtime ObserverCapacity):
// the largest number of inputs, MFs, rules and regressor lag (samples) over the six observers.
struct EmittedCapacity {
  std::size_t inputs = 0;
  std::size_t mfs = 0;
  std::size_t rules = 0;
  std::size_t lag = 0;
};

struct EmitSummary {
  std::vector<EmittedFile> files;
  std::string input_hash;       // "fnv1a64:0123456789abcdef"
  std::size_t table_bytes = 0;  // static footprint of the constexpr tables (sizeof, this host)
  // EmitFdi only (zero otherwise): the sizes of the emitted FdiSystem, for the C interface.
  EmittedCapacity capacity;        // `Capacity` of fdi_tables.h
  std::size_t rewind_samples = 0;  // `kRewindSamples` of fdi_tables.h (MaxRewind)
  std::string BriefReport() const;
};

// Generates the files in memory. Throws Error when the options are invalid.
EmitSummary EmitFdi(const FdiObserverSet& observers, const FdiConfig& config,
                    const EmitOptions& options = {});

// Writes the files into `dir` (created if missing), each atomically.
void WriteEmitted(const EmitSummary& summary, const std::string& dir);

// FNV-1a 64 of a byte string.
std::uint64_t Fnv1a64(const std::string& bytes, std::uint64_t seed = 0xcbf29ce484222325ULL);

}  // namespace anfis::codegen
