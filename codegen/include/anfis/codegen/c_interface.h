// The C interface of the generated FDI (issue 6 item 2): firmware written in C calls the
// generated C++ (emitter.h) through two more files, named <prefix><name>:
//   fdi_c.h   C99 header, usable from C and C++ (extern "C"): plain structs for the inputs and the
//             outputs of one sample (runtime::FdiInput/FdiOutput with C types), the alarm and
//             init-status codes, the sample time the observers were trained for, and the
//             caller-owned state (an aligned byte store large enough for the FdiSystem on any
//             target: no heap), with <c>init() and <c>step()
//   fdi_c.cc  the two functions over the generated FdiSystem; static_asserts that the state store
//             is large and aligned enough for the FdiSystem of the target it is compiled for, that
//             the scalar types agree and that the C codes equal the runtime's enumerators
// <c> is the C++ namespace with "::" as "_" plus "_" (anfis_fdi -> anfis_fdi_init); macros take
// it in upper case (ANFIS_FDI_ALARM_NONE). The state size is an upper bound computed from the
// observers' capacity and the rewind window of the emitter's summary (StateBytesBound); the
// static_assert, not the bound, is what guarantees it on a target.
// Determinism: the text depends only on the inputs and options (same banner as the tables).
#pragma once

#include <cstddef>
#include <vector>

#include "anfis/codegen/emitter.h"
#include "anfis/core/fdi/fdi_config.h"

namespace anfis::codegen {

// The C files for the FDI that EmitFdi(observers, config, options) produced as `fdi` (its
// capacity and rewind_samples size the state). Throws Error when the options are invalid or `fdi`
// is not the summary of an FDI emission.
std::vector<EmittedFile> EmitCInterface(const EmitSummary& fdi, const FdiConfig& config,
                                        const EmitOptions& options);

// Bytes of caller-owned state the C header declares for an FdiSystem<T, Capacity<.., max_lag>,
// rewind> with sizeof(T) = scalar_bytes: an upper bound over targets with pointers and size_t of
// at most 8 bytes.
std::size_t StateBytesBound(std::size_t scalar_bytes, std::size_t max_lag, std::size_t rewind);

}  // namespace anfis::codegen
