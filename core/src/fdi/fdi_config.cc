#include "anfis/core/fdi/fdi_config.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <vector>

#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/json_cursor.h"
#include "anfis/core/util/number_format.h"

namespace anfis {

namespace {

using nlohmann::ordered_json;

using runtime::FdiFieldKind;
using runtime::FdiParam;
using runtime::FdiParamField;
using runtime::kFdiParamFields;

constexpr long long kMaxCount = 0xffffffffLL;  // persistence and hold-off counters are 32-bit

// Keys of the root that are not FDI parameters (runtime::FdiParameters) but the host's.
const char* const kHostKeys[] = {"schema",  "description", "sample_time_s",
                                 "band_cm", "calibration", "one_step_predictors"};

// The parts of a field's JSON pointer ("/mmo/thresholds_cm/#/a" -> mmo, thresholds_cm, #, a).
std::vector<std::string> PathTokens(const char* path) {
  std::vector<std::string> out;
  std::string part;
  for (const char* c = path + 1;; ++c) {
    if (*c == '/' || *c == '\0') {
      out.push_back(part);
      part.clear();
      if (*c == '\0') break;
    } else {
      part += *c;
    }
  }
  return out;
}

// The prefix of a pointer template up to (not including) token n, e.g. "/mmo/thresholds_cm".
std::string Prefix(const std::vector<std::string>& tokens, std::size_t n) {
  std::string s;
  for (std::size_t k = 0; k < n; ++k) s += "/" + tokens[k];
  return s;
}

// Keys an object at pointer template `prefix` may hold: the next token of every field under it
// (in the order of the list), and the host's keys at the root.
std::vector<std::string> KnownKeys(const std::string& prefix) {
  std::vector<std::string> keys;
  if (prefix.empty()) keys.assign(std::begin(kHostKeys), std::end(kHostKeys));
  for (const FdiParamField& f : kFdiParamFields) {
    if (f.derived()) continue;
    const std::vector<std::string> t = PathTokens(f.path);
    for (std::size_t n = 0; n < t.size(); ++n) {
      if (Prefix(t, n) != prefix) continue;
      if (std::find(keys.begin(), keys.end(), t[n]) == keys.end()) keys.push_back(t[n]);
    }
  }
  return keys;
}

// The object `c` at pointer template `prefix` must hold only the keys of the list.
void RejectUnknownKeys(const JsonCursor& c, const std::string& prefix) {
  c.RequireObject();
  const std::vector<std::string> known = KnownKeys(prefix);
  for (auto it = c.raw().begin(); it != c.raw().end(); ++it) {
    if (std::find(known.begin(), known.end(), it.key()) != known.end()) continue;
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    c[it.key()].Fail("unknown field (expected one of: " + list + ")");
  }
}

// What an array of the wrong size is told (the file's arrays and their meaning).
std::string WrongSize(const std::string& prefix, std::size_t expected, std::size_t found) {
  if (prefix == "/sensor_alarms/thresholds")
    return "must hold 3 rows (states 1-3), found " + std::to_string(found);
  if (prefix == "/sensor_alarms/thresholds/#")
    return "must hold 3 thresholds (eta_1i, eta_2i, eta_3i)";
  if (prefix == "/mmo/observers") return "must name 3 observers (the MMOs of states 1, 2, 3)";
  if (prefix == "/mmo/thresholds_cm") return "must hold 3 objects (one per MMO)";
  return "expected " + std::to_string(expected) + " numbers, found " + std::to_string(found);
}

// The cursor of element (i, j) of field f: every object on the way checked for unknown keys and
// every array for its size. Returns false (and leaves *at at the object) when the last key is
// missing and the field is optional.
bool Locate(const JsonCursor& root, const FdiParamField& f, std::size_t i, std::size_t j,
            JsonCursor* at) {
  const std::vector<std::string> t = PathTokens(f.path);
  JsonCursor c = root;
  std::size_t index = 0;
  for (std::size_t n = 0; n < t.size(); ++n) {
    const std::string prefix = Prefix(t, n);
    if (t[n] == "#") {
      const std::size_t dim = f.dims[index];
      if (c.Size() != dim) c.Fail(WrongSize(prefix, dim, c.Size()));
      c = c[index == 0 ? i : j];
      ++index;
      continue;
    }
    RejectUnknownKeys(c, prefix);
    // An optional field may be missing, and so may an object that holds only optional fields.
    if (f.optional() && !c.Has(t[n])) {
      *at = c;
      return false;
    }
    c = c[t[n]];
  }
  *at = c;
  return true;
}

// Element (i, j) of field f as the double the runtime's field list takes (runtime::
// SetFdiParamValue); the type checks only: ranges are the runtime's (CheckFdiParameters).
double ReadElement(const JsonCursor& root, const FdiParamField& f, std::size_t i, std::size_t j,
                   double sample_time_s) {
  if (f.derived()) return sample_time_s;  // the controllers' sample time is the file's
  JsonCursor c = root;
  if (!Locate(root, f, i, j, &c)) return f.default_value;
  switch (f.kind) {
    case FdiFieldKind::kReal:
      return c.Number();
    case FdiFieldKind::kCount:
      return static_cast<double>(c.IntegerInRange(0, kMaxCount));
    case FdiFieldKind::kFlag:
      return c.Bool() ? 1.0 : 0.0;
    case FdiFieldKind::kChoice: {
      const runtime::FdiChoices& choices = *runtime::FdiParamChoices(f.id);
      std::vector<std::string> names(choices.names, choices.names + choices.count);
      const std::string name = c.Choice(names);
      for (std::size_t k = 0; k < choices.count; ++k) {
        if (name == choices.names[k]) return static_cast<double>(k);
      }
      return 0.0;
    }
    case FdiFieldKind::kSlot: {
      const std::string name = c.String();
      const int slot = FdiObserverSlot(name);
      if (slot < 0) c.Fail("\"" + name + "\" is not one of x12, x13, x21, x23, x31, x32");
      return slot;
    }
  }
  return 0.0;
}

// The message of a refused element (runtime::FdiParamCheck), at its JSON pointer.
[[noreturn]] void Refuse(const JsonCursor& root, const runtime::FdiParameters<double>& p,
                         const runtime::FdiParamCheck& check) {
  const FdiParamField& f = runtime::FdiParamFieldOf(check.field);
  JsonCursor c = root;
  Locate(root, f, check.i, check.j, &c);
  const double v = runtime::FdiParamValue(p, check.field, check.i, check.j);
  const bool count = f.kind == FdiFieldKind::kCount;
  const std::string value = count ? std::to_string(static_cast<long long>(v)) : FormatMaxDigits(v);
  const auto bound = [count](double b) {
    return count ? std::to_string(static_cast<long long>(b)) : FormatMaxDigits(b);
  };
  switch (check.problem) {
    case runtime::FdiParamProblem::kRepeated:
      c.Fail("\"" + FdiObserverNames()[static_cast<std::size_t>(v)] + "\" is already MMO " +
             std::to_string(check.other + 1));
    case runtime::FdiParamProblem::kNotAbove: {
      const FdiParamField& other = runtime::FdiParamFieldOf(f.above);
      c.Fail("must be > " + PathTokens(other.path).back() + " (" +
             FormatFixedPrintf(runtime::FdiParamValue(p, f.above, check.i, check.j), 6) + ")");
    }
    case runtime::FdiParamProblem::kNotFinite:
      c.Fail("number is not finite");
    case runtime::FdiParamProblem::kBelowMin:
    case runtime::FdiParamProblem::kAboveMax:
    case runtime::FdiParamProblem::kOk:
      break;
  }
  if (!count && std::isinf(f.hi)) {
    c.Fail(std::string("must be ") + (f.lo_open() ? "> " : ">= ") + bound(f.lo) + ", found " +
           value);
  }
  c.Fail(value + " is outside [" + bound(f.lo) + ", " + bound(f.hi) + "]");
}

}  // namespace

const std::array<std::string, 6>& FdiObserverNames() {
  static const std::array<std::string, 6> names = {
      runtime::kFdiObserverSlotNames[0], runtime::kFdiObserverSlotNames[1],
      runtime::kFdiObserverSlotNames[2], runtime::kFdiObserverSlotNames[3],
      runtime::kFdiObserverSlotNames[4], runtime::kFdiObserverSlotNames[5]};
  return names;
}

int FdiObserverSlot(const std::string& name) {
  for (size_t s = 0; s < FdiObserverNames().size(); ++s) {
    if (FdiObserverNames()[s] == name) return static_cast<int>(s);
  }
  return -1;
}

FdiConfig ParseFdiConfig(const std::string& text, const std::string& source) {
  const JsonCursor root = JsonCursor::Parse(text, source);
  root.RequireObject();
  RejectUnknownKeys(root, "");
  const std::string schema = root["schema"].String();
  if (schema != kFdiConfigSchema) {
    root["schema"].Fail("expected \"" + std::string(kFdiConfigSchema) + "\", found \"" + schema +
                        "\"");
  }
  FdiConfig out;
  out.source = source;
  out.description = root.StringOr("description", "");
  out.sample_time_s = root["sample_time_s"].PositiveNumber();
  runtime::FdiParameters<double>& p = out.params;

  if (root.Has("band_cm")) {
    const std::vector<double> band = root["band_cm"].NumberArray(2);
    if (!(band[0] < band[1])) root["band_cm"].Fail("needs min < max");
    out.band_min_cm = band[0];
    out.band_max_cm = band[1];
  }
  // Every parameter of the field list (runtime/fdi_fields.h), then the runtime's one validation.
  for (const FdiParamField& f : kFdiParamFields) {
    for (std::size_t i = 0; i < f.dims[0]; ++i) {
      for (std::size_t j = 0; j < f.dims[1]; ++j) {
        runtime::SetFdiParamValue(&p, f.id, i, j, ReadElement(root, f, i, j, out.sample_time_s));
      }
    }
  }
  const runtime::FdiParamCheck check =
      runtime::CheckFdiParameters(p, static_cast<std::size_t>(kFdiMaxRewindSamples));
  if (!check.ok()) Refuse(root, p, check);

  if (root.Has("one_step_predictors")) {
    const JsonCursor list = root["one_step_predictors"];
    if (p.detection != runtime::DetectionFunction::kOneStep &&
        p.mmo_form != runtime::MmoForm::kOneStep) {
      list.Fail(
          "one-step predictors serve the one-step forms only (/actuator_detection/function "
          "or /mmo/form \"one_step\")");
    }
    for (size_t k = 0; k < list.Size(); ++k) {
      const int slot = FdiObserverSlot(list[k].Choice(
          std::vector<std::string>(FdiObserverNames().begin(), FdiObserverNames().end())));
      if (!out.one_step_predictors.empty() && slot <= out.one_step_predictors.back()) {
        list[k].Fail("list each observer once, in the order x12, x13, x21, x23, x31, x32");
      }
      out.one_step_predictors.push_back(slot);
    }
  }
  if (root.Has("calibration")) {
    root["calibration"].RequireObject();
    out.calibration = root["calibration"].raw();
  }
  return out;
}

FdiConfig LoadFdiConfig(const std::string& path) { return ParseFdiConfig(ReadFile(path), path); }

ordered_json FdiConfigJson(const FdiConfig& c) {
  const runtime::FdiParameters<double>& p = c.params;
  ordered_json j;
  j["schema"] = kFdiConfigSchema;
  j["description"] = c.description;
  j["sample_time_s"] = c.sample_time_s;
  j["band_cm"] = {c.band_min_cm, c.band_max_cm};
  if (!c.one_step_predictors.empty()) {
    ordered_json& list = j["one_step_predictors"] = ordered_json::array();
    for (const int slot : c.one_step_predictors) {
      list.push_back(FdiObserverNames()[static_cast<size_t>(slot)]);
    }
  }
  for (const FdiParamField& f : kFdiParamFields) {
    if (f.derived()) continue;  // written once, at its own key
    const std::vector<std::string> t = PathTokens(f.path);
    for (std::size_t i = 0; i < f.dims[0]; ++i) {
      for (std::size_t k = 0; k < f.dims[1]; ++k) {
        ordered_json* node = &j;
        std::size_t index = 0;
        for (const std::string& token : t) {
          node = token == "#" ? &(*node)[index++ == 0 ? i : k] : &(*node)[token];
        }
        const double v = runtime::FdiParamValue(p, f.id, i, k);
        switch (f.kind) {
          case FdiFieldKind::kReal:
            *node = v;
            break;
          case FdiFieldKind::kCount:
            *node = static_cast<std::uint32_t>(v);
            break;
          case FdiFieldKind::kFlag:
            *node = v != 0.0;
            break;
          case FdiFieldKind::kChoice:
            *node = runtime::FdiParamChoices(f.id)->names[static_cast<std::size_t>(v)];
            break;
          case FdiFieldKind::kSlot:
            *node = FdiObserverNames()[static_cast<std::size_t>(v)];
            break;
        }
      }
    }
  }
  j["calibration"] = ordered_json::parse(c.calibration.dump());
  return j;
}

void SaveFdiConfig(const FdiConfig& config, const std::string& path) {
  WriteFileAtomically(path, DumpJson(FdiConfigJson(config)));
}

}  // namespace anfis
