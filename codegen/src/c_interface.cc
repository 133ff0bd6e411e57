// The C interface of the generated FDI (c_interface.h).
#include "anfis/codegen/c_interface.h"

#include <cctype>
#include <string>

#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"
#include "anfis/core/util/version.h"
#include "anfis/runtime/dedicated_observer.h"
#include "anfis/runtime/fdi_fields.h"
#include "anfis/runtime/fdi_system.h"

namespace anfis::codegen {
namespace {

// Observers an FdiSystem holds: the six dedicated ones, three twins and 3 x 4 MMO copies.
constexpr std::size_t kObservers =
    runtime::kNumObserverSlots + 3 + 3 * static_cast<std::size_t>(runtime::kMmoNumModels);
// Everything of an FdiSystem but the observers and the ring (parameters, detectors, confirmation,
// controllers, counters, flags): measured 896 B for double, 552 B for float on x86-64 (sizeof(Fdi)
// minus the observers and the ring), bounded generously.
constexpr std::size_t kFixedBytes = 2048;
constexpr std::size_t kWordBytes = 8;  // largest pointer, size_t and alignment considered

std::size_t RoundUp(std::size_t n, std::size_t to) { return (n + to - 1) / to * to; }

// "a::b" -> "a_b_".
std::string CPrefix(const std::string& name_space) {
  std::string out;
  for (std::size_t i = 0; i < name_space.size(); ++i) {
    if (name_space.compare(i, 2, "::") == 0) {
      out += '_';
      ++i;
    } else {
      out += name_space[i];
    }
  }
  return out + "_";
}

std::string Upper(const std::string& s) {
  std::string out;
  for (const char c : s) {
    out += std::isalnum(static_cast<unsigned char>(c))
               ? static_cast<char>(std::toupper(static_cast<unsigned char>(c)))
               : '_';
  }
  return out;
}

// A double as a C literal that reads back exactly.
std::string DoubleLiteral(double v) {
  std::string s = FormatMaxDigits(v);
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

// The C type of an output field: the scalar, or the fixed-width integer of a flag, code or index.
std::string CType(runtime::FdiOutKind kind, const std::string& scalar) {
  switch (kind) {
    case runtime::FdiOutKind::kReal:
      return scalar;
    case runtime::FdiOutKind::kIndex:
      return "int32_t";
    case runtime::FdiOutKind::kFlag:
    case runtime::FdiOutKind::kCode:
      break;
  }
  return "uint8_t";
}

// "[6]", "[3][4]" or "" for the dimensions of an output field.
std::string Dims(const runtime::FdiOutField& f) {
  std::string d;
  if (f.dims[0] > 1) d += "[" + std::to_string(f.dims[0]) + "]";
  if (f.dims[1] > 1) d += "[" + std::to_string(f.dims[1]) + "]";
  return d;
}

// The members of the C output struct: every output of the field list (runtime/fdi_fields.h) that
// has a C name, in its order, each after its comment ('~' = the macro prefix m).
std::string OutputMembers(const std::string& scalar, const std::string& m) {
  std::string h;
  for (const runtime::FdiOutField& f : runtime::kFdiOutFields) {
    if (f.c_name == nullptr) continue;
    std::string comment = f.c_comment;
    for (std::size_t at; (at = comment.find('~')) != std::string::npos;) comment.replace(at, 1, m);
    h += "  /* " + comment + " */\n  " + CType(f.kind, scalar) + " " + f.c_name + Dims(f) + ";\n";
  }
  return h;
}

// The copy of FdiOutput `o` into the C struct `out`, field by field of the list.
std::string OutputCopy() {
  std::string c;
  for (const runtime::FdiOutField& f : runtime::kFdiOutFields) {
    if (f.c_name == nullptr) continue;
    std::string from = std::string("o.") + f.member;
    std::string to = std::string("out->") + f.c_name;
    std::string indent = "  ";
    std::string loops;
    const char* const names[2] = {"i", "j"};
    for (int k = 0; k < 2; ++k) {
      if (f.dims[k] <= 1) continue;
      loops += indent + "for (int " + names[k] + " = 0; " + names[k] + " < " +
               std::to_string(f.dims[k]) + "; ++" + names[k] + ") {\n";
      to += std::string("[") + names[k] + "]";
      indent += "  ";
    }
    switch (f.kind) {
      case runtime::FdiOutKind::kReal:
        break;
      case runtime::FdiOutKind::kFlag:
        from = "Flag(" + from + ")";
        break;
      case runtime::FdiOutKind::kCode:
        from = "static_cast<std::uint8_t>(" + from + ")";
        break;
      case runtime::FdiOutKind::kIndex:
        from = "static_cast<std::int32_t>(" + from + ")";
        break;
    }
    c += loops + indent + to + " = " + from + ";\n";
    for (indent.resize(indent.size() - 2); indent.size() >= 2; indent.resize(indent.size() - 2)) {
      c += indent + "}\n";
    }
  }
  return c;
}

std::string Header(const std::string& banner, const std::string& p, const std::string& m,
                   const std::string& guard, const char* scalar, const std::string& name_space,
                   double sample_time_s, std::size_t state_bytes) {
  const std::string s = p + "scalar";
  std::string h = banner;
  h += "// C interface of the generated FDI (namespace " + name_space + ", scalar " + scalar +
       "), C99 and C++.\n"
       "// The caller owns the state (" +
       p +
       "state: static or on its stack, no heap), calls\n"
       "// " +
       p +
       "init() once with the measured levels and the valve commands in force, then\n"
       "// " +
       p + "step() once every " + m +
       "SAMPLE_TIME_S seconds with the levels measured at\n"
       "// that sample and the commands the valves received during the last sample; step()\n"
       "// returns the estimates, the decision functions, the flags and the alarm, and the "
       "commands\n"
       "// u1, u2 to apply until the next sample (runtime/fdi_system.h). Neither call allocates,\n"
       "// throws or blocks; step() before a successful init() returns zeros.\n";
  h += "#ifndef " + guard + "\n#define " + guard + "\n\n#include <stdint.h>\n\n";
  h += "#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n";
  h += std::string("typedef ") + scalar + " " + s + ";\n\n";
  h += "/* Sample time the observers were identified with, s. */\n";
  h += "#define " + m + "SAMPLE_TIME_S " + DoubleLiteral(sample_time_s) + "\n";
  h += "/* Bytes of " + p + "state (an upper bound; " + p + "fdi_c.cc checks it per target). */\n";
  h += "#define " + m + "STATE_BYTES " + std::to_string(state_bytes) + "u\n\n";
  h += "/* Confirmed actuator alarm (output.alarm, output.candidate), eq. (23). */\n";
  h += "#define " + m + "ALARM_NONE 0\n";
  h += "#define " + m + "ALARM_STUCK_AT_MINIMUM 1\n";
  h += "#define " + m + "ALARM_STUCK_AT_MAXIMUM 2\n";
  h += "#define " + m + "ALARM_STUCK_AT_LAST_POSITION 3\n";
  h += "#define " + m + "ALARM_CONTROLLER_FAILURE 4\n";
  h += "/* " + p + "init() results. */\n";
  h += "#define " + m + "INIT_OK 0\n";
  h += "#define " + m + "INIT_BAD_OBSERVER 1\n";
  h += "#define " + m + "INIT_BAD_PARAMETERS 2\n";
  h += "/* output.observer_status[]. */\n";
  h += "#define " + m + "OBSERVER_OK 0\n";
  h += "#define " + m + "OBSERVER_SATURATED 1\n";
  h += "#define " + m + "OBSERVER_HELD 2\n";
  h += "#define " + m + "OBSERVER_UNBOUND 3\n\n";
  h += "/* One sample k. */\n";
  h += "typedef struct {\n";
  h += "  /* measured levels h1, h2, h3 at sample k, cm */\n  " + s + " h_cm[3];\n";
  h += "  /* u1 as CV1 received it during (k-1, k], % */\n  " + s + " u1_seen_pct;\n";
  h += "  /* u2 applied during (k-1, k], % */\n  " + s + " u2_seen_pct;\n";
  h += "  /* u1 loop current, 4-20 mA */\n  " + s + " u1_loop_ma;\n";
  h += "  /* h3 set point, cm */\n  " + s + " h3_ref_cm;\n";
  h += "} " + p + "input;\n\n";
  h += "/* What the FDI computed at sample k; flags are 0 or 1. */\n";
  h += "typedef struct {\n";
  h += OutputMembers(s, m);
  h += "} " + p + "output;\n\n";
  h += "/* Caller-owned state of one FDI: opaque, aligned for every member type. */\n";
  h += "typedef struct {\n  union {\n    unsigned char bytes[" + m +
       "STATE_BYTES];\n"
       "    double align_double;\n    uint64_t align_u64;\n    void* align_pointer;\n"
       "  } storage;\n} " +
       p + "state;\n\n";
  h += "/* Starts the FDI in *state at the measured levels (cm) with the commands in force (%):\n"
       " * every observer from a steady history, the u1 loop bumpless. Returns " +
       m + "INIT_*. */\n";
  h += "int " + p + "init(" + p + "state* state, const " + s + " h_cm[3],\n    " + s + " u1_pct, " +
       s + " u2_pct);\n\n";
  h += "/* One sample: reads *in, writes every field of *out. */\n";
  h += "void " + p + "step(" + p + "state* state, const " + p + "input* in,\n    " + p +
       "output* out);\n\n";
  h += "#ifdef __cplusplus\n}  /* extern \"C\" */\n#endif\n\n#endif  /* " + guard + " */\n";
  return h;
}

std::string Source(const std::string& banner, const std::string& p, const std::string& m,
                   const EmitOptions& options) {
  const std::string ns = "::" + options.name_space;
  const std::string inc = options.include_prefix;
  std::string c = banner;
  c += "// The C interface (" + options.file_prefix + "fdi_c.h) over the generated FdiSystem.\n";
  c += "#include \"" + inc + options.file_prefix + "fdi_c.h\"\n\n";
  c += "#include <cstdint>\n#include <new>\n#include <type_traits>\n\n";
  c += "#include \"" + inc + options.file_prefix + "fdi_tables.h\"\n\n";
  c += "namespace {\n\n";
  c += "using Fdi = " + ns + "::Fdi;\nusing Scalar = " + ns + "::Scalar;\n\n";
  c += "// The state store holds the FdiSystem of this target; nothing ever destroys it.\n";
  c += "static_assert(std::is_same<Scalar, " + p + "scalar>::value, \"scalar types differ\");\n";
  c += "static_assert(sizeof(Fdi) <= sizeof(" + p + "state), \"" + m +
       "STATE_BYTES too small for this target\");\n";
  c += "static_assert(alignof(Fdi) <= alignof(" + p + "state), \"" + p +
       "state under-aligned for this target\");\n";
  c += "static_assert(std::is_trivially_destructible<Fdi>::value, \"the state is never "
       "destroyed\");\n";
  const char* alarms[] = {"NONE", "STUCK_AT_MINIMUM", "STUCK_AT_MAXIMUM", "STUCK_AT_LAST_POSITION",
                          "CONTROLLER_FAILURE"};
  const char* faults[] = {"kNone", "kStuckAtMinimum", "kStuckAtMaximum", "kStuckAtLastPosition",
                          "kControllerFailure"};
  for (int i = 0; i < 5; ++i) {
    c += std::string("static_assert(") + m + "ALARM_" + alarms[i] +
         " == static_cast<int>(::anfis::runtime::ActuatorFault::" + faults[i] +
         "), \"alarm codes\");\n";
  }
  const char* inits[] = {"OK", "BAD_OBSERVER", "BAD_PARAMETERS"};
  const char* statuses[] = {"kOk", "kBadObserver", "kBadParameters"};
  for (int i = 0; i < 3; ++i) {
    c += std::string("static_assert(") + m + "INIT_" + inits[i] +
         " == static_cast<int>(::anfis::runtime::FdiInitStatus::" + statuses[i] +
         "), \"init codes\");\n";
  }
  const char* obs[] = {"OK", "SATURATED", "HELD", "UNBOUND"};
  const char* obs_status[] = {"kOk", "kSaturated", "kHeld", "kUnbound"};
  for (int i = 0; i < 4; ++i) {
    c += std::string("static_assert(") + m + "OBSERVER_" + obs[i] +
         " == static_cast<int>(::anfis::runtime::ObserverStatus::" + obs_status[i] +
         "), \"observer status codes\");\n";
  }
  c += "\nFdi* StateOf(" + p +
       "state* state) {\n"
       "  return std::launder(reinterpret_cast<Fdi*>(state->storage.bytes));\n}\n\n";
  c += "std::uint8_t Flag(bool b) { return b ? std::uint8_t{1} : std::uint8_t{0}; }\n\n";
  c += "}  // namespace\n\n";
  c += "extern \"C\" int " + p + "init(" + p + "state* state, const " + p + "scalar h_cm[3], " + p +
       "scalar u1_pct,\n    " + p + "scalar u2_pct) {\n";
  c += "  Fdi* fdi = ::new (static_cast<void*>(state->storage.bytes)) Fdi;\n";
  c += "  return static_cast<int>(fdi->Init(" + ns + "::kFdiTables, h_cm, u1_pct, u2_pct));\n}\n\n";
  c += "extern \"C\" void " + p + "step(" + p + "state* state, const " + p + "input* in, " + p +
       "output* out) {\n";
  c += "  ::anfis::runtime::FdiInput<Scalar> x{};\n";
  c += "  for (int i = 0; i < 3; ++i) x.h_cm[i] = in->h_cm[i];\n";
  c += "  x.u1_seen_pct = in->u1_seen_pct;\n  x.u2_seen_pct = in->u2_seen_pct;\n";
  c += "  x.u1_loop_ma = in->u1_loop_ma;\n  x.h3_ref_cm = in->h3_ref_cm;\n";
  c += "  const ::anfis::runtime::FdiOutput<Scalar> o = StateOf(state)->Step(x);\n";
  c += OutputCopy();
  c += "}\n";
  return c;
}

}  // namespace

std::size_t StateBytesBound(std::size_t scalar_bytes, std::size_t max_lag, std::size_t rewind) {
  const std::size_t history = max_lag + 1;  // DedicatedObserver's ring, samples
  const std::size_t signals = runtime::kNumObserverSignals + 1;  // + its own estimate
  // Table pointer, signal and estimate history, two counters, the estimate.
  const std::size_t observer = RoundUp(
      kWordBytes + history * signals * scalar_bytes + 2 * kWordBytes + scalar_bytes, kWordBytes);
  // Ring of rewind + 1 samples with their set points.
  const std::size_t ring = (rewind + 1) * signals * scalar_bytes;
  // The one-step detector: its residual ring, scales and deviations (one_step_detector.h).
  const std::size_t one_step =
      (runtime::kOneStepMaxWindow * 3 + runtime::kOneStepMaxBias) * scalar_bytes;
  // The one-step MMOs' paths from each candidate change time (one_step_mmo.h), in each of the
  // three MMOs: A's and B's path and error per later candidate, G's three sums per candidate.
  const std::size_t candidates =
      3 * (2 * 2 * 2 * runtime::kOneStepMmoMaxSlack + 3 * runtime::kOneStepMmoMaxCandidates) *
      scalar_bytes;
  return RoundUp(kObservers * observer + ring + one_step + candidates + kFixedBytes, kWordBytes);
}

std::vector<EmittedFile> EmitCInterface(const EmitSummary& fdi, const FdiConfig& config,
                                        const EmitOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error("emit options", why);
  // The sizes the emitter fitted to the observers (EmitSummary::capacity, rewind_samples).
  if (fdi.capacity.inputs == 0) {
    throw Error("C interface", "the summary is not of an FDI emission (EmitFdi): no capacity");
  }
  const bool is_float = options.scalar == Scalar::kFloat;
  const std::size_t state_bytes = StateBytesBound(is_float ? sizeof(float) : sizeof(double),
                                                  fdi.capacity.lag, fdi.rewind_samples);

  const std::string banner = std::string("// GENERATED by anfis ") + Version() + " from " +
                             fdi.input_hash + ". DO NOT EDIT.\n";
  const std::string p = CPrefix(options.name_space);
  const std::string m = Upper(p);
  const std::string header_name = options.file_prefix + "fdi_c.h";
  std::vector<EmittedFile> out;
  out.push_back({header_name,
                 Header(banner, p, m, m + Upper(header_name) + "_", is_float ? "float" : "double",
                        options.name_space, config.sample_time_s, state_bytes)});
  out.push_back({options.file_prefix + "fdi_c.cc", Source(banner, p, m, options)});
  return out;
}

}  // namespace anfis::codegen
