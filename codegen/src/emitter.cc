#include "anfis/codegen/emitter.h"

#include <algorithm>
#include <cctype>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <utility>

#include "anfis/core/model/model_json.h"
#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/json_cursor.h"
#include "anfis/core/util/version.h"
#include "emit_text.h"

namespace anfis::codegen {

namespace {

using internal::CommentBlock;
using internal::CommentText;
using internal::Hex64;
using internal::JoinItems;
using internal::JoinNumbers;
using internal::NumberFormat;
using internal::ReciprocalsFit;
using runtime::FdiParameters;

bool IsIdentifier(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

// C++ keywords and alternative tokens (C++20 included, so the code still builds there).
bool IsKeyword(const std::string& s) {
  static const std::string kKeywords =
      " alignas alignof and and_eq asm auto bitand bitor bool break case catch char char8_t"
      " char16_t char32_t class compl concept const consteval constexpr constinit const_cast"
      " continue co_await co_return co_yield decltype default delete do double dynamic_cast else"
      " enum explicit export extern false float for friend goto if inline int long mutable"
      " namespace new noexcept not not_eq nullptr operator or or_eq private protected public"
      " register reinterpret_cast requires return short signed sizeof static static_assert"
      " static_cast struct switch template this thread_local throw true try typedef typeid"
      " typename union unsigned using virtual void volatile wchar_t while xor xor_eq ";
  return kKeywords.find(" " + s + " ") != std::string::npos;
}

// Names the implementation reserves: a leading underscore (reserved at global scope, and with an
// upper-case letter everywhere) or a double underscore.
bool IsReserved(const std::string& s) {
  return (!s.empty() && s[0] == '_') || s.find("__") != std::string::npos;
}

std::string Upper(const std::string& name) {
  std::string s = name;
  if (!s.empty()) s[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(s[0])));
  return s;
}

// Static footprint of one observer's constexpr data in scalar T (sizeof on this host).
template <typename T>
std::size_t ObserverBytes(std::size_t n, std::size_t num_mfs, std::size_t num_cons,
                          std::size_t num_regs, bool grid, bool reciprocals) {
  return num_mfs * sizeof(runtime::MembershipKind) +
         (num_mfs * runtime::kMembershipParamStride + 2 * n + num_cons) * sizeof(T) +
         (reciprocals ? (n + num_mfs) * sizeof(T) : 0) + (grid ? n * sizeof(std::size_t) : 0) +
         num_regs * sizeof(runtime::ObserverRegressorRef) + sizeof(runtime::ObserverTable<T>);
}

const char* SignalEnum(runtime::ObserverSignal s) {
  switch (s) {
    case runtime::ObserverSignal::kH1:
      return "kH1";
    case runtime::ObserverSignal::kH2:
      return "kH2";
    case runtime::ObserverSignal::kH3:
      return "kH3";
    case runtime::ObserverSignal::kU1:
      return "kU1";
    case runtime::ObserverSignal::kU2:
      return "kU2";
    case runtime::ObserverSignal::kSelf:
      return "kSelf";
  }
  return "kSelf";
}

// The C++ name of a set entry's table: kX12 ... for the observers, kX12OneStep ... for the
// one-step predictors.
std::string TableId(std::size_t entry) {
  const std::size_t slot = entry % 6;
  return "k" + Upper(FdiObserverNames()[slot]) + (entry >= 6 ? "OneStep" : "");
}

std::string EmitObserver(const FdiObserverSet& set, std::size_t entry, const FdiConfig& config,
                         const NumberFormat& fmt, EmittedCapacity* max_sizes, std::size_t* bytes) {
  const std::size_t slot = entry % 6;
  const AnfisModel& m = set.model(entry);
  const runtime::SugenoView<double> v = m.View();
  const std::string id = TableId(entry);
  const std::size_t n = v.num_inputs, num_mfs = runtime::SugenoNumMfs(v);
  const std::size_t num_cons = v.num_rules * runtime::SugenoConsequentStride(n);
  const bool scatter = v.partition == runtime::Partition::kScatter;
  std::string s;
  std::string about = FdiObserverNames()[slot] + (entry >= 6 ? " (one-step predictor)" : "") +
                      ": " + m.output() + " estimated from";
  for (const ModelInput& in : m.inputs()) about += " " + in.name;
  about += "; " + std::to_string(v.num_rules) + " rules, " + (scatter ? "scatter" : "grid") +
           " partition, " + std::to_string(num_mfs) + " MFs.";
  s += CommentBlock(about);
  std::vector<std::string> kinds;
  for (std::size_t k = 0; k < num_mfs; ++k) {
    kinds.push_back(v.mf_kinds[k] == runtime::MembershipKind::kGaussian
                        ? "::anfis::runtime::MembershipKind::kGaussian"
                        : "::anfis::runtime::MembershipKind::kGeneralizedBell");
  }
  s += "inline constexpr ::anfis::runtime::MembershipKind " + id + "MfKinds[" +
       std::to_string(num_mfs) + "] = {" + JoinItems(kinds, 2) + "};\n";
  const std::size_t num_params = num_mfs * runtime::kMembershipParamStride;
  s += "inline constexpr Scalar " + id + "MfParams[" + std::to_string(num_params) + "] = {" +
       JoinNumbers(v.mf_params, num_params, fmt, 3) + "};\n";
  s += "inline constexpr Scalar " + id + "Offsets[" + std::to_string(n) + "] = {" +
       JoinNumbers(v.input_offsets, n, fmt, 4) + "};\n";
  s += "inline constexpr Scalar " + id + "Scales[" + std::to_string(n) + "] = {" +
       JoinNumbers(v.input_scales, n, fmt, 4) + "};\n";
  s += "inline constexpr Scalar " + id + "Consequents[" + std::to_string(num_cons) + "] = {" +
       JoinNumbers(v.consequents, num_cons, fmt, static_cast<int>(n + 1)) + "};\n";
  std::string mf_counts = "nullptr";
  if (!scatter) {
    std::vector<std::string> counts;
    for (std::size_t i = 0; i < n; ++i) counts.push_back(std::to_string(v.mf_counts[i]) + "u");
    s += "inline constexpr std::size_t " + id + "MfCounts[" + std::to_string(n) + "] = {" +
         JoinItems(counts, 8) + "};\n";
    mf_counts = id + "MfCounts";
  }
  const auto& regs = set.regressors(entry);
  std::vector<std::string> refs;
  std::size_t lag = 0;
  for (const runtime::ObserverRegressorRef& r : regs) {
    refs.push_back(std::string("{::anfis::runtime::ObserverSignal::") + SignalEnum(r.signal) +
                   ", " + std::to_string(r.lag) + "u}");
    lag = std::max<std::size_t>(lag, r.lag);
  }
  s += "inline constexpr ::anfis::runtime::ObserverRegressorRef " + id + "Regressors[" +
       std::to_string(regs.size()) + "] = {" + JoinItems(refs, 2) + "};\n";
  const runtime::ObserverTable<double>& host = set.table(entry);
  const bool fast = ReciprocalsFit(v, host.reciprocals, fmt.scalar());
  std::string reciprocals = "nullptr, nullptr";
  if (fast) {
    s += "// 1 / scale and 1 / sigma: the fast path (runtime/sugeno_fast.h).\n";
    s += "inline constexpr Scalar " + id + "InvScales[" + std::to_string(n) + "] = {" +
         JoinNumbers(host.reciprocals.inv_scales, n, fmt, 4) + "};\n";
    s += "inline constexpr Scalar " + id + "InvWidths[" + std::to_string(num_mfs) + "] = {" +
         JoinNumbers(host.reciprocals.inv_widths, num_mfs, fmt, 4) + "};\n";
    reciprocals = id + "InvScales, " + id + "InvWidths";
  }
  // state, sensor: x_ij 1-based, as the set read them from the model.
  s += "inline constexpr ::anfis::runtime::ObserverTable<Scalar> " + id + " = {\n    {" +
       (scatter ? "::anfis::runtime::Partition::kScatter" : "::anfis::runtime::Partition::kGrid") +
       ", " + std::to_string(n) + "u, " + std::to_string(v.num_rules) + "u, " + mf_counts + ", " +
       id + "MfKinds, " + id + "MfParams,\n     " + id + "Offsets, " + id + "Scales, " + id +
       "Consequents},\n    " + id + "Regressors, " + fmt(config.band_min_cm) + ", " +
       fmt(config.band_max_cm) + ",\n    " + std::to_string(host.state) + "u, " +
       std::to_string(host.sensor) + "u, {" + reciprocals + "}};\n\n";
  *bytes += fmt.size() == sizeof(float)
                ? ObserverBytes<float>(n, num_mfs, num_cons, regs.size(), !scatter, fast)
                : ObserverBytes<double>(n, num_mfs, num_cons, regs.size(), !scatter, fast);
  max_sizes->inputs = std::max(max_sizes->inputs, n);
  max_sizes->mfs = std::max(max_sizes->mfs, num_mfs);
  max_sizes->rules = std::max(max_sizes->rules, v.num_rules);
  max_sizes->lag = std::max(max_sizes->lag, lag);
  return s;
}

std::string U32(std::uint32_t v) { return std::to_string(v) + "u"; }
std::string Bool(bool b) { return b ? "true" : "false"; }

// "mmo_thresholds[i].gamma_a" with i, j = 1, 0 -> "mmo_thresholds[1].gamma_a".
std::string MemberAt(const char* member, std::size_t i, std::size_t j) {
  std::string s = member;
  for (const auto& [name, value] : {std::pair<const char*, std::size_t>{"[i]", i}, {"[j]", j}}) {
    const std::size_t at = s.find(name);
    if (at != std::string::npos) s.replace(at, 3, "[" + std::to_string(value) + "]");
  }
  return s;
}

// Every parameter of the field list (runtime/fdi_fields.h), in its order.
std::string EmitParameters(const FdiParameters<double>& p, const NumberFormat& fmt) {
  std::string s = "constexpr ::anfis::runtime::FdiParameters<Scalar> MakeFdiParameters() {\n";
  s += "  ::anfis::runtime::FdiParameters<Scalar> p{};\n";
  for (const runtime::FdiParamField& f : runtime::kFdiParamFields) {
    if (f.comment != nullptr) s += std::string("  // ") + f.comment + "\n";
    for (std::size_t i = 0; i < f.dims[0]; ++i) {
      for (std::size_t j = 0; j < f.dims[1]; ++j) {
        const double v = runtime::FdiParamValue(p, f.id, i, j);
        std::string value;
        switch (f.kind) {
          case runtime::FdiFieldKind::kReal:
            value = fmt(v) + ";";
            break;
          case runtime::FdiFieldKind::kCount:
            value = U32(static_cast<std::uint32_t>(v)) + ";";
            break;
          case runtime::FdiFieldKind::kFlag:
            value = Bool(v != 0.0) + ";";
            break;
          case runtime::FdiFieldKind::kChoice: {
            const runtime::FdiChoices& c = *runtime::FdiParamChoices(f.id);
            value = std::string(c.type) + "::" + c.enumerators[static_cast<std::size_t>(v)] + ";";
            break;
          }
          case runtime::FdiFieldKind::kSlot:
            value = U32(static_cast<std::uint32_t>(v)) + ";  // " +
                    FdiObserverNames()[static_cast<std::size_t>(v)];
            break;
        }
        s += "  p." + MemberAt(f.member, i, j) + " = " + value + "\n";
      }
    }
  }
  s += "  return p;\n}\n";
  return s;
}

}  // namespace

std::uint64_t Fnv1a64(const std::string& bytes, std::uint64_t seed) {
  std::uint64_t h = seed;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

bool EmitOptions::IsValid(std::string* error) const {
  if (name_space.empty()) {
    *error = "--namespace must not be empty";
    return false;
  }
  // Every "::"-separated part must be an identifier, so "a::" and "::a" fail on an empty part.
  bool first = true;
  for (std::size_t pos = 0;;) {
    const std::size_t sep = name_space.find("::", pos);
    const std::string part = name_space.substr(pos, sep == std::string::npos ? sep : sep - pos);
    if (!IsIdentifier(part)) {
      *error = "--namespace \"" + name_space + "\" is not a C++ namespace name (\"" + part +
               "\" is not an identifier)";
      return false;
    }
    if (IsKeyword(part) || IsReserved(part) || (first && part == "std")) {
      *error = "--namespace \"" + name_space + "\": \"" + part +
               "\" is a C++ keyword or a name reserved to the implementation";
      return false;
    }
    first = false;
    if (sep == std::string::npos) break;
    pos = sep + 2;
  }
  if (name_space == "anfis::runtime") {
    *error = "--namespace \"anfis::runtime\" would clash with the runtime's own names (kX12 ...)";
    return false;
  }
  const bool prefix_ok = std::all_of(file_prefix.begin(), file_prefix.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
  if (!prefix_ok) {
    *error = "--prefix \"" + file_prefix + "\" may hold letters, digits, '_', '-' and '.' only";
    return false;
  }
  // The include prefix goes between the quotes of an #include: no quote, backslash or control
  // character, and no absolute path (the generated files must not depend on this machine).
  const bool include_ok = std::all_of(include_prefix.begin(), include_prefix.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u >= 0x20 && u != 0x7f && c != '"' && c != '\\';
  });
  if (!include_ok || (!include_prefix.empty() && include_prefix[0] == '/')) {
    *error = "--include-prefix \"" + CommentText(include_prefix) +
             "\" must be a relative path without quotes, backslashes or control characters";
    return false;
  }
  return true;
}

std::string EmitSummary::BriefReport() const {
  std::string s = "emitted";
  for (const auto& f : files) s += " " + f.name + " (" + std::to_string(f.contents.size()) + " B)";
  return s + "; inputs " + input_hash + "; tables " + std::to_string(table_bytes) + " B";
}

EmitSummary EmitFdi(const FdiObserverSet& observers, const FdiConfig& config,
                    const EmitOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error("emit options", why);
  const NumberFormat fmt(options.scalar);

  // The hash covers the canonical JSON of every input, so any change of a model or of the
  // configuration changes the banner.
  std::uint64_t hash = Fnv1a64(DumpJson(FdiConfigJson(config)));
  for (std::size_t s = 0; s < 6; ++s) hash = Fnv1a64(ModelToJson(observers.model(s)), hash);
  // The predictors the configuration uses.
  observers.RequirePredictors(config);
  for (const int slot : config.one_step_predictors) {
    const auto s = static_cast<std::size_t>(slot);
    hash = Fnv1a64(ModelToJson(observers.model(6 + s)), hash);
  }
  EmitSummary out;
  out.input_hash = "fnv1a64:" + Hex64(hash);
  const std::string banner = std::string("// GENERATED by anfis ") + Version() + " from " +
                             out.input_hash + ". DO NOT EDIT.\n";

  EmittedCapacity& sizes = out.capacity;
  std::string tables;
  for (std::size_t s = 0; s < 6; ++s) {
    tables += EmitObserver(observers, s, config, fmt, &sizes, &out.table_bytes);
  }
  std::string predictors;
  if (!config.one_step_predictors.empty()) {
    std::vector<std::string> items(6, "nullptr");
    for (const int slot : config.one_step_predictors) {
      const auto s = static_cast<std::size_t>(slot);
      tables += EmitObserver(observers, 6 + s, config, fmt, &sizes, &out.table_bytes);
      items[s] = "&" + TableId(6 + s);
    }
    for (std::size_t s = 0; s < 6; ++s) predictors += (s == 0 ? "{" : ", ") + items[s];
    predictors += "}";
  }
  out.rewind_samples = config.params.mmo_rewind_samples;
  out.table_bytes += options.scalar == Scalar::kFloat ? sizeof(runtime::FdiTables<float>)
                                                      : sizeof(runtime::FdiTables<double>);

  const std::string header_name = options.file_prefix + "fdi_tables.h";
  const std::string cc_name = options.file_prefix + "fdi.cc";
  std::string h = banner;
  h +=
      CommentBlock(std::string("The six dedicated observers and the FDI configuration as constexpr "
                               "data for runtime::FdiSystem (runtime/fdi_system.h). Scalar: ") +
                   fmt.type() + ". Compile and link " + cc_name +
                   ": it holds the one instantiation of the FDI, declared extern here.");
  if (!config.description.empty()) h += CommentBlock("Configuration: " + config.description);
  h += "#pragma once\n\n#include <cstddef>\n#include <cstdint>\n\n#include "
       "\"anfis/runtime/fdi_system.h\"\n\n";
  h += "namespace " + options.name_space + " {\n\n";
  h += std::string("using Scalar = ") + fmt.type() + ";\n\n";
  h += tables;
  h += EmitParameters(config.params, fmt);
  h += "\ninline constexpr ::anfis::runtime::FdiTables<Scalar> kFdiTables = {\n    {&kX12, &kX13, "
       "&kX21, &kX23, &kX31, &kX32}, MakeFdiParameters()" +
       (config.one_step_predictors.empty() ? std::string() : ",\n    " + predictors) + "};\n\n";
  h += "// Storage fitted to these observers: inputs, MFs, rules, lag.\n";
  h += "using Capacity = ::anfis::runtime::ObserverCapacity<" + std::to_string(sizes.inputs) +
       ", " + std::to_string(sizes.mfs) + ", " + std::to_string(sizes.rules) + ", " +
       std::to_string(sizes.lag) + ">;\n";
  h +=
      "inline constexpr std::size_t kRewindSamples = " + std::to_string(out.rewind_samples) + ";\n";
  h += "using Fdi = ::anfis::runtime::FdiSystem<Scalar, Capacity, kRewindSamples>;\n\n";
  h += "}  // namespace " + options.name_space + "\n\n";
  const std::string& ns = options.name_space;
  const std::string instance = "::anfis::runtime::FdiSystem<\n    " + ns + "::Scalar, " + ns +
                               "::Capacity, " + ns + "::kRewindSamples>";
  h += "// Instantiated once, in " + cc_name + ".\n";
  h += "extern template class " + instance + ";\n";

  std::string cc = banner;
  cc += "// One explicit instantiation of the runtime FDI over the generated tables.\n";
  cc += "#include \"" + options.include_prefix + header_name + "\"\n\n";
  cc += "template class " + instance + ";\n";

  out.files.push_back({header_name, h});
  out.files.push_back({cc_name, cc});
  return out;
}

void WriteEmitted(const EmitSummary& summary, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(dir, "cannot create the folder: " + ec.message());
  for (const EmittedFile& f : summary.files) WriteFileAtomically(dir + "/" + f.name, f.contents);
}

}  // namespace anfis::codegen
