// The code generator's text (codegen/emitter.h): the golden files of the default models, the
// determinism and the banner, the hash, exact round trips of every number, grid partitions, and the
// errors of bad options and bad models.
#include "anfis/codegen/emitter.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "anfis/codegen/c_interface.h"
#include "anfis/core/fdi/fdi_config.h"
#include "anfis/core/fdi/fdi_observers.h"
#include "anfis/core/model/model_json.h"
#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/version.h"
#include "generated_text.h"

namespace anfis::codegen {
namespace {

using codegen_test::ArrayLiterals;

namespace fs = std::filesystem;

const char kModels[] = "models/observers";
const char kFdi[] = "models/fdi.json";

FdiObserverSet LoadSet(const FdiConfig& c, const std::string& dir = kModels) {
  return FdiObserverSet::Load(dir, c.sample_time_s, c.band_min_cm, c.band_max_cm);
}

std::array<AnfisModel, 6> CopyModels(const FdiObserverSet& set) {
  std::array<AnfisModel, 6> m;
  for (std::size_t s = 0; s < 6; ++s) m[s] = set.model(s);
  return m;
}

// `models` as the six observers, no one-step predictor.
FdiObserverSet ObserversOnly(std::array<AnfisModel, 6> models, const FdiConfig& c) {
  std::array<std::string, 6> sources;
  for (std::size_t s = 0; s < 6; ++s) sources[s] = "memory/" + FdiObserverNames()[s];
  return FdiObserverSet::FromModels(std::move(models), sources, c.sample_time_s, c.band_min_cm,
                                    c.band_max_cm);
}

// `models` as the six observers, with the committed one-step predictors (which the default
// configuration names).
FdiObserverSet FromModels(std::array<AnfisModel, 6> models, const FdiConfig& c) {
  FdiObserverSet set = ObserversOnly(std::move(models), c);
  const FdiObserverSet committed = LoadSet(c);
  for (std::size_t s = 0; s < 6; ++s) {
    if (!committed.has_predictor(s)) continue;
    set.AddPredictor(s, committed.model(6 + s), committed.source(6 + s), c.sample_time_s,
                     c.band_min_cm, c.band_max_cm);
  }
  return set;
}

const std::string& FileText(const EmitSummary& sum, const std::string& name) {
  for (const EmittedFile& f : sum.files) {
    if (f.name == name) return f.contents;
  }
  ADD_FAILURE() << "no emitted file " << name;
  static const std::string kNone;
  return kNone;
}

std::uint64_t Bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}
std::uint32_t Bits(float v) {
  std::uint32_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

double ParseDouble(const std::string& literal) {
  char* end = nullptr;
  const double v = std::strtod(literal.c_str(), &end);
  EXPECT_EQ(*end, '\0') << "not a whole double literal: " << literal;
  return v;
}

float ParseFloat(const std::string& literal) {
  EXPECT_EQ(literal.back(), 'f') << literal;
  char* end = nullptr;
  const float v = std::strtof(literal.c_str(), &end);
  EXPECT_STREQ(end, "f") << "not a whole float literal: " << literal;
  return v;
}

// The values of one observer's arrays taken straight from its JSON file (scatter partition:
// rule r has MF r on every input), in the runtime layout of sugeno.h.
struct JsonArrays {
  std::vector<double> mf_params, offsets, scales, consequents;
};

JsonArrays ReadScatterModelJson(const std::string& path) {
  const nlohmann::json j = nlohmann::json::parse(ReadFile(path));
  EXPECT_EQ(j.at("partition"), "scatter") << path;
  JsonArrays a;
  const std::size_t n = j.at("inputs").size(), rules = j.at("rules").size();
  for (const auto& in : j.at("inputs")) {
    a.offsets.push_back(in.at("offset").get<double>());
    a.scales.push_back(in.at("scale").get<double>());
  }
  a.mf_params.assign(n * rules * 3, 0.0);
  for (std::size_t r = 0; r < rules; ++r) {
    const auto& rule = j.at("rules")[r];
    for (std::size_t i = 0; i < n; ++i) {
      const auto& mf = rule.at("mfs")[i];
      double* p = &a.mf_params[(i * rules + r) * 3];
      p[0] = mf.at("c").get<double>();
      if (mf.at("type") == "gaussian") {
        p[1] = mf.at("sigma").get<double>();
      } else {
        p[1] = mf.at("a").get<double>();
        p[2] = mf.at("b").get<double>();
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      a.consequents.push_back(rule.at("coefficients")[i].get<double>());
    }
    a.consequents.push_back(rule.at("constant").get<double>());
  }
  return a;
}

std::string ObserverId(std::size_t slot) {
  std::string name = FdiObserverNames()[slot];
  name[0] = 'X';
  return "k" + name;
}

void ExpectSameText(const std::string& actual, const std::string& golden_path) {
  const std::string golden = ReadFile(golden_path);
  if (actual == golden) return;
  std::size_t line = 1, at = 0;
  while (at < actual.size() && at < golden.size() && actual[at] == golden[at]) {
    if (actual[at++] == '\n') ++line;
  }
  ADD_FAILURE() << golden_path << " differs from the generated code from line " << line
                << ".\nIf the change of the generated code is intended (a new emitter, new "
                << "models), regenerate the golden files from the source tree with\n"
                << "  tests/golden/update.sh <build-dir>      (e.g. tests/golden/update.sh build)\n"
                << "and review the diff before committing it.";
}

// Whether `pattern` matches `text` at `at`: 'd' a digit, 'x' a lower-case hex digit, anything
// else itself. (Not std::regex: GCC 12 warns inside it under -O3 with the sanitizers.)
bool MatchesAt(const std::string& text, std::size_t at, const std::string& pattern) {
  if (at + pattern.size() > text.size()) return false;
  for (std::size_t k = 0; k < pattern.size(); ++k) {
    const char c = text[at + k];
    const bool digit = c >= '0' && c <= '9';
    if (pattern[k] == 'd'   ? !digit
        : pattern[k] == 'x' ? !(digit || (c >= 'a' && c <= 'f'))
                            : c != pattern[k]) {
      return false;
    }
  }
  return true;
}

bool HoldsDateOrTime(const std::string& text) {
  for (std::size_t at = 0; at < text.size(); ++at) {
    if (MatchesAt(text, at, "dddd-dd-dd") || MatchesAt(text, at, "dd:dd:dd")) return true;
  }
  return false;
}

// The floating-point literals of C++ code (no comments), as written: a number with a '.' or an
// exponent, with its sign; integer literals ("7u") and digits inside identifiers are skipped.
std::vector<std::string> FloatingLiterals(const std::string& code) {
  std::vector<std::string> out;
  const auto is_word = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  };
  for (std::size_t i = 0; i < code.size();) {
    if (std::isalpha(static_cast<unsigned char>(code[i])) || code[i] == '_') {
      while (i < code.size() && is_word(code[i])) ++i;
      continue;
    }
    if (!std::isdigit(static_cast<unsigned char>(code[i]))) {
      ++i;
      continue;
    }
    const std::size_t start = i > 0 && code[i - 1] == '-' ? i - 1 : i;
    while (i < code.size() &&
           (std::isdigit(static_cast<unsigned char>(code[i])) || code[i] == '.' || code[i] == 'e' ||
            ((code[i] == '-' || code[i] == '+') && code[i - 1] == 'e'))) {
      ++i;
    }
    const std::string token = code.substr(start, i - start);
    if (token.find_first_of(".e") != std::string::npos) out.push_back(token);
    while (i < code.size() && is_word(code[i])) ++i;  // a suffix
  }
  return out;
}

class EmitterTest : public ::testing::Test {
 protected:
  EmitterTest() : config_(LoadFdiConfig(kFdi)), set_(LoadSet(config_)) {}
  FdiConfig config_;
  FdiObserverSet set_;
};

TEST_F(EmitterTest, InProcessOutputMatchesTheGoldenFiles) {
  const EmitSummary sum = EmitFdi(set_, config_);
  ASSERT_EQ(sum.files.size(), 2u);
  EXPECT_EQ(sum.files[0].name, "fdi_tables.h");
  EXPECT_EQ(sum.files[1].name, "fdi.cc");
  ExpectSameText(FileText(sum, "fdi_tables.h"), "tests/golden/fdi_tables.h");
  ExpectSameText(FileText(sum, "fdi.cc"), "tests/golden/fdi.cc");
}

// What the build ran (`anfis emit` through cmake/AnfisGenerated.cmake) is the golden code too.
TEST_F(EmitterTest, BuildStepOutputMatchesTheGoldenFiles) {
  const std::string dir = ANFIS_GENERATED_DOUBLE_DIR;
  ExpectSameText(ReadFile(dir + "/fdi_tables.h"), "tests/golden/fdi_tables.h");
  ExpectSameText(ReadFile(dir + "/fdi.cc"), "tests/golden/fdi.cc");
}

TEST_F(EmitterTest, IdenticalInputsGiveIdenticalBytesWhereverTheyLie) {
  const EmitSummary a = EmitFdi(set_, config_);
  const EmitSummary b = EmitFdi(LoadSet(config_), LoadFdiConfig(kFdi));
  // The same files copied to another folder: paths must not leak into the output.
  const fs::path copy =
      fs::temp_directory_path() / ("anfis_codegen_copy_" + std::to_string(::getpid()));
  fs::create_directories(copy);
  fs::copy(kModels, copy / "observers", fs::copy_options::recursive);
  fs::copy_file(kFdi, copy / "fdi.json");
  const FdiConfig moved_config = LoadFdiConfig((copy / "fdi.json").string());
  const EmitSummary c = EmitFdi(LoadSet(moved_config, (copy / "observers").string()), moved_config);
  fs::remove_all(copy);
  for (std::size_t f = 0; f < 2; ++f) {
    EXPECT_EQ(a.files[f].contents, b.files[f].contents) << a.files[f].name;
    EXPECT_EQ(a.files[f].contents, c.files[f].contents) << a.files[f].name;
  }
  EXPECT_EQ(a.input_hash, c.input_hash);
}

TEST_F(EmitterTest, BannerNamesVersionAndHashAndNothingOfThisMachine) {
  const EmitSummary sum = EmitFdi(set_, config_);
  const std::string source_dir = ANFIS_SOURCE_DIR;
  const std::string cwd = fs::current_path().string();
  const std::string lead = "// GENERATED by anfis ", from = " from ", tail = ". DO NOT EDIT.";
  for (const EmittedFile& f : sum.files) {
    const std::string first = f.contents.substr(0, f.contents.find('\n'));
    ASSERT_EQ(first.rfind(lead, 0), 0u) << f.name << ": " << first;
    const std::size_t at = first.find(from);
    ASSERT_NE(at, std::string::npos) << first;
    EXPECT_EQ(first.substr(lead.size(), at - lead.size()), Version()) << first;
    const std::string hash = first.substr(at + from.size());
    EXPECT_TRUE(MatchesAt(hash, 0, "fnv1a64:xxxxxxxxxxxxxxxx" + tail)) << first;
    EXPECT_EQ(hash.size(), 24 + tail.size()) << first;
    EXPECT_EQ(hash.substr(0, 24), sum.input_hash);
    EXPECT_EQ(f.contents.find(source_dir), std::string::npos) << f.name;
    EXPECT_EQ(f.contents.find(cwd), std::string::npos) << f.name;
    EXPECT_EQ(f.contents.find("/tmp"), std::string::npos) << f.name;
    EXPECT_FALSE(HoldsDateOrTime(f.contents)) << f.name << " holds a date or a time";
    EXPECT_EQ(f.contents.find(" \n"), std::string::npos) << f.name << ": trailing blanks";
  }
}

TEST(Fnv1a64, KnownVectors) {
  EXPECT_EQ(Fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(Fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(Fnv1a64("foobar"), 0x85944171f73967e8ULL);
  // Chaining equals hashing the concatenation.
  EXPECT_EQ(Fnv1a64("bar", Fnv1a64("foo")), Fnv1a64("foobar"));
}

TEST_F(EmitterTest, ChangedModelOrConfigurationChangesTheHash) {
  const EmitSummary base = EmitFdi(set_, config_);
  // The same content through another path (in memory) gives the same hash.
  EXPECT_EQ(EmitFdi(FromModels(CopyModels(set_), config_), config_).input_hash, base.input_hash);

  std::array<AnfisModel, 6> models = CopyModels(set_);
  double* q = models[runtime::kX23].mutable_consequents();
  q[5] = std::nextafter(q[5], 1e300);  // one ulp in one consequent of x23
  const EmitSummary model_changed = EmitFdi(FromModels(std::move(models), config_), config_);
  EXPECT_NE(model_changed.input_hash, base.input_hash);
  EXPECT_NE(model_changed.files[0].contents, base.files[0].contents);

  FdiConfig config = config_;
  config.params.actuator.persistence += 1;
  const EmitSummary config_changed = EmitFdi(set_, config);
  EXPECT_NE(config_changed.input_hash, base.input_hash);
  EXPECT_NE(config_changed.input_hash, model_changed.input_hash);

  // The options are not inputs: another namespace keeps the hash, changes the text.
  EmitOptions other;
  other.name_space = "fw::fdi";
  const EmitSummary renamed = EmitFdi(set_, config_, other);
  EXPECT_EQ(renamed.input_hash, base.input_hash);
  EXPECT_NE(renamed.files[0].contents.find("namespace fw::fdi {"), std::string::npos);
}

// The default configuration names one-step predictors: it emits their tables beside the
// observers' and points FdiTables::predictors at them; the predictors are inputs of the hash; a
// missing one is an error.
TEST_F(EmitterTest, OneStepPredictorsAreEmittedAndHashed) {
  const FdiConfig variant = LoadFdiConfig(kFdi);
  const EmitSummary with = EmitFdi(set_, variant);
  const std::string& h = FileText(with, "fdi_tables.h");
  EXPECT_NE(h.find("ObserverTable<Scalar> kX12OneStep = {"), std::string::npos);
  EXPECT_NE(h.find("ObserverTable<Scalar> kX13OneStep = {"), std::string::npos);
  EXPECT_EQ(h.find("kX23OneStep"), std::string::npos);
  EXPECT_NE(h.find("{&kX12OneStep, &kX13OneStep, nullptr, nullptr, nullptr, nullptr}};"),
            std::string::npos);
  FdiConfig none = variant;
  none.one_step_predictors.clear();
  const EmitSummary without = EmitFdi(set_, none);
  EXPECT_EQ(FileText(without, "fdi_tables.h").find("kX12OneStep"), std::string::npos);
  EXPECT_NE(with.input_hash, without.input_hash);
  EXPECT_GT(with.table_bytes, without.table_bytes);
  // Another predictor model, same configuration: another hash.
  FdiObserverSet other = LoadSet(variant);
  AnfisModel changed = set_.model(6 + runtime::kX12);
  changed.mutable_consequents()[0] = std::nextafter(changed.mutable_consequents()[0], 1e300);
  other.AddPredictor(runtime::kX12, std::move(changed), "memory/x12", variant.sample_time_s,
                     variant.band_min_cm, variant.band_max_cm);
  EXPECT_NE(EmitFdi(other, variant).input_hash, with.input_hash);
  // Observers without predictors under the variant: refused at the pointer.
  try {
    (void)EmitFdi(ObserversOnly(CopyModels(set_), variant), variant);
    ADD_FAILURE() << "emitted without the predictors";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/one_step_predictors/0"), std::string::npos) << e.what();
  }
}

TEST_F(EmitterTest, EveryDoubleLiteralIsTheJsonValueBitForBit) {
  const std::string text = FileText(EmitFdi(set_, config_), "fdi_tables.h");
  std::size_t compared = 0;
  for (std::size_t s = 0; s < 6; ++s) {
    const std::string id = ObserverId(s);
    const JsonArrays json =
        ReadScatterModelJson(std::string(kModels) + "/" + FdiObserverNames()[s] + ".json");
    const std::pair<const char*, const std::vector<double>*> arrays[] = {
        {"MfParams", &json.mf_params},
        {"Offsets", &json.offsets},
        {"Scales", &json.scales},
        {"Consequents", &json.consequents}};
    for (const auto& [suffix, expected] : arrays) {
      const std::vector<std::string> literals = ArrayLiterals(text, id + suffix);
      ASSERT_EQ(literals.size(), expected->size()) << id << suffix;
      for (std::size_t k = 0; k < literals.size(); ++k) {
        EXPECT_EQ(Bits(ParseDouble(literals[k])), Bits((*expected)[k]))
            << id << suffix << "[" << k << "] = " << literals[k];
        ++compared;
      }
    }
    // The fast path's reciprocals (runtime/sugeno_fast.h): 1.0 / scale and 1.0 / sigma of the
    // JSON values, the doubles the interpreter computes.
    const std::vector<std::string> inv_scales = ArrayLiterals(text, id + "InvScales");
    ASSERT_EQ(inv_scales.size(), json.scales.size()) << id;
    for (std::size_t k = 0; k < inv_scales.size(); ++k) {
      EXPECT_EQ(Bits(ParseDouble(inv_scales[k])), Bits(1.0 / json.scales[k])) << id << " " << k;
    }
    const std::vector<std::string> inv_widths = ArrayLiterals(text, id + "InvWidths");
    ASSERT_EQ(inv_widths.size() * 3, json.mf_params.size()) << id;
    for (std::size_t k = 0; k < inv_widths.size(); ++k) {
      EXPECT_EQ(Bits(ParseDouble(inv_widths[k])), Bits(1.0 / json.mf_params[k * 3 + 1]))
          << id << " " << k;
    }
  }
  EXPECT_GT(compared, 1000u);

  // Every floating literal anywhere in the header (MF tables, thresholds, gains, band) is written
  // in the canonical max_digits10 form and is a number of the JSON inputs, bit for bit, or (the
  // reciprocals checked above) 1.0 / such a number.
  std::set<std::uint64_t> json_values = {Bits(0.0)};  // 0.0: a Gaussian's unused shape slot
  std::set<std::uint64_t> reciprocals;
  const auto collect = [&](const auto& self, const nlohmann::json& j) -> void {
    if (j.is_number()) {
      json_values.insert(Bits(j.get<double>()));
      if (j.get<double>() != 0.0) reciprocals.insert(Bits(1.0 / j.get<double>()));
    }
    if (j.is_structured()) {
      for (const auto& child : j) self(self, child);
    }
  };
  collect(collect, nlohmann::json::parse(ReadFile(kFdi)));
  for (const std::string& name : FdiObserverNames()) {
    collect(collect, nlohmann::json::parse(ReadFile(std::string(kModels) + "/" + name + ".json")));
    const fs::path predictor = fs::path(kModels) / kOneStepPredictorDir / (name + ".json");
    if (fs::exists(predictor)) collect(collect, nlohmann::json::parse(ReadFile(predictor)));
  }
  std::string code;  // the text without its comments (the banner's version is no literal)
  for (std::size_t pos = 0; pos < text.size();) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(pos, end - pos);
    code += line.substr(0, line.find("//")) + "\n";
    pos = end + 1;
  }
  std::size_t literals = 0;
  for (const std::string& token : FloatingLiterals(code)) {
    const double v = ParseDouble(token);
    char canonical[64];
    std::snprintf(canonical, sizeof canonical, "%.17g", v);
    std::string expect = canonical;
    if (expect.find_first_of(".e") == std::string::npos) expect += ".0";
    EXPECT_EQ(token, expect) << "not printed with max_digits10";
    EXPECT_TRUE(json_values.count(Bits(v)) + reciprocals.count(Bits(v)) > 0)
        << token << " is no number of the JSON inputs nor the reciprocal of one";
    ++literals;
  }
  EXPECT_GT(literals, compared);  // the parameters and the band are in too
}

TEST_F(EmitterTest, FloatLiteralsAreTheNearestFloatsOfTheJsonValues) {
  EmitOptions options;
  options.scalar = Scalar::kFloat;
  const std::string text = FileText(EmitFdi(set_, config_, options), "fdi_tables.h");
  EXPECT_NE(text.find("using Scalar = float;"), std::string::npos);
  for (std::size_t s = 0; s < 6; ++s) {
    const std::string id = ObserverId(s);
    const JsonArrays json =
        ReadScatterModelJson(std::string(kModels) + "/" + FdiObserverNames()[s] + ".json");
    const std::vector<std::string> literals = ArrayLiterals(text, id + "Consequents");
    ASSERT_EQ(literals.size(), json.consequents.size());
    for (std::size_t k = 0; k < literals.size(); ++k) {
      EXPECT_EQ(Bits(ParseFloat(literals[k])), Bits(static_cast<float>(json.consequents[k])))
          << id << "Consequents[" << k << "] = " << literals[k];
    }
    const std::vector<std::string> mfs = ArrayLiterals(text, id + "MfParams");
    ASSERT_EQ(mfs.size(), json.mf_params.size());
    for (std::size_t k = 0; k < mfs.size(); ++k) {
      EXPECT_EQ(Bits(ParseFloat(mfs[k])), Bits(static_cast<float>(json.mf_params[k]))) << mfs[k];
    }
  }
}

TEST_F(EmitterTest, AValueBeyondFloatIsAnErrorNotInfinity) {
  std::array<AnfisModel, 6> models = CopyModels(set_);
  models[runtime::kX31].mutable_consequents()[0] = 1e39;  // a double, but above FLT_MAX
  const FdiObserverSet big = FromModels(std::move(models), config_);
  EXPECT_NO_THROW(EmitFdi(big, config_));
  EmitOptions options;
  options.scalar = Scalar::kFloat;
  try {
    EmitFdi(big, config_, options);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    // The value as the double it is (1e39 printed with 17 digits).
    EXPECT_NE(std::string(e.what()).find("the value 9.9999999999999994e+38 is not a finite float"),
              std::string::npos)
        << e.what();
  }
}

// Grid partitions (none among the default models): MF counts, bell MFs and the capacity.
TEST_F(EmitterTest, GridModelsEmitMfCountsBellKindsAndTheirCapacity) {
  std::array<AnfisModel, 6> models;
  for (std::size_t s = 0; s < 6; ++s) {
    const AnfisModel& src = set_.model(s);
    std::vector<std::size_t> counts(src.num_inputs(), 1);
    counts[0] = 3;
    counts[1] = 2;
    AnfisModel g = AnfisModel::Grid(src.inputs(), counts);
    g.set_name(src.name());
    g.set_kind(ModelKind::kObserver);
    g.set_output(src.output());
    g.set_sample_time_s(src.sample_time_s());
    for (std::size_t i = 0; i < g.num_inputs(); ++i) g.set_scaling(i, src.offset(i), src.scale(i));
    g.set_mf(0, 1, MembershipFunction::Bell(0.4, 2.5, 0.5));
    for (std::size_t r = 0; r < g.num_rules(); ++r) {
      g.set_consequent(r, std::vector<double>(g.num_inputs(), 0.125 * static_cast<double>(r)), 0.5);
    }
    models[s] = std::move(g);
  }
  // Expected: n inputs with 3, 2, 1, ... MFs, i.e. n + 3 MFs and 6 rules per observer.
  std::size_t max_inputs = 0, max_lag = 0;
  for (std::size_t s = 0; s < 6; ++s) {
    max_inputs = std::max(max_inputs, set_.model(s).num_inputs());
    for (const ModelInput& in : set_.model(s).inputs()) {
      max_lag = std::max(max_lag, static_cast<std::size_t>(in.lag));
    }
  }
  const std::size_t n23 = set_.model(runtime::kX23).num_inputs();
  const std::size_t n12 = set_.model(runtime::kX12).num_inputs();
  // The observers alone: the capacity below is theirs (the predictors have their own shapes).
  FdiConfig no_predictors = config_;
  no_predictors.one_step_predictors.clear();
  const std::string text = FileText(
      EmitFdi(ObserversOnly(std::move(models), no_predictors), no_predictors), "fdi_tables.h");
  const std::vector<std::string> counts = ArrayLiterals(text, "kX23MfCounts");
  ASSERT_EQ(counts.size(), n23);
  EXPECT_EQ(counts[0], "3u");
  EXPECT_EQ(counts[1], "2u");
  EXPECT_EQ(counts[n23 - 1], "1u");
  EXPECT_NE(text.find("{::anfis::runtime::Partition::kGrid, " + std::to_string(n23) +
                      "u, 6u, kX23MfCounts,"),
            std::string::npos);
  const std::vector<std::string> kinds = ArrayLiterals(text, "kX12MfKinds");
  ASSERT_EQ(kinds.size(), n12 + 3);
  EXPECT_EQ(kinds[1], "::anfis::runtime::MembershipKind::kGeneralizedBell");
  EXPECT_EQ(kinds[0], "::anfis::runtime::MembershipKind::kGaussian");
  const std::vector<std::string> params = ArrayLiterals(text, "kX12MfParams");
  ASSERT_EQ(params.size(), (n12 + 3) * 3);
  EXPECT_EQ(params[3], "0.5");  // centre, width, slope of the bell
  EXPECT_EQ(params[4], "0.40000000000000002");
  EXPECT_EQ(params[5], "2.5");
  EXPECT_NE(text.find("using Capacity = ::anfis::runtime::ObserverCapacity<" +
                      std::to_string(max_inputs) + ", " + std::to_string(max_inputs + 3) + ", 6, " +
                      std::to_string(max_lag) + ">;"),
            std::string::npos);
  // A bell MF keeps its observer off the fast path (each of these has one): no reciprocals.
  // Every table names its x_ij.
  EXPECT_EQ(text.find("InvWidths"), std::string::npos);
  EXPECT_NE(text.find("kX12Regressors, -10.0, 70.0,\n    1u, 2u, {nullptr, nullptr}};"),
            std::string::npos);
  EXPECT_NE(text.find("kX23Regressors, -10.0, 70.0,\n    2u, 3u, {nullptr, nullptr}};"),
            std::string::npos);
}

// A width whose reciprocal a float cannot hold (1 / 1e-39 > FLT_MAX) keeps the float build of
// that observer on the plain path; the double build, and the other observers, keep theirs.
TEST_F(EmitterTest, ReciprocalsAFloatCannotHoldAreLeftOut) {
  std::array<AnfisModel, 6> models = CopyModels(set_);
  MembershipFunction mf = models[runtime::kX31].mf(1, 0);
  mf.width = 1e-39;
  models[runtime::kX31].set_mf(1, 0, mf);
  const FdiObserverSet narrow = FromModels(std::move(models), config_);
  const std::string d = FileText(EmitFdi(narrow, config_), "fdi_tables.h");
  EXPECT_NE(d.find("2u, 1u, {kX21InvScales, kX21InvWidths}};"), std::string::npos);
  EXPECT_NE(d.find("3u, 1u, {kX31InvScales, kX31InvWidths}};"), std::string::npos);
  EmitOptions options;
  options.scalar = Scalar::kFloat;
  const std::string f = FileText(EmitFdi(narrow, config_, options), "fdi_tables.h");
  EXPECT_NE(f.find("2u, 1u, {kX21InvScales, kX21InvWidths}};"), std::string::npos);
  EXPECT_NE(f.find("3u, 1u, {nullptr, nullptr}};"), std::string::npos);
  EXPECT_EQ(f.find("kX31InvWidths"), std::string::npos);
}

TEST(EmitOptions, RejectsNamespacesThatAreNotCxxNamespaceNames) {
  const char* bad[] = {
      "",    "1fdi",     "a::",  "::a",     "a:::b",          "a-b",     "a b", "int",
      "std", "std::fdi", "_fdi", "fdi__v2", "anfis::runtime", "a::class"};
  for (const char* ns : bad) {
    EmitOptions o;
    o.name_space = ns;
    std::string why;
    EXPECT_FALSE(o.IsValid(&why)) << "\"" << ns << "\"";
    EXPECT_NE(why.find("--namespace"), std::string::npos) << why;
  }
  const char* good[] = {"a", "fw::fdi_v2", "anfis", "anfis::fdi", "std_fdi", "my::std"};
  for (const char* ns : good) {
    EmitOptions o;
    o.name_space = ns;
    std::string why;
    EXPECT_TRUE(o.IsValid(&why)) << ns << ": " << why;
  }
}

TEST(EmitOptions, RejectsFilePrefixesAndIncludePrefixesThatCouldEscape) {
  for (const char* prefix : {"a/b", "../x", "a b", "a\"", "x\\y"}) {
    EmitOptions o;
    o.file_prefix = prefix;
    std::string why;
    EXPECT_FALSE(o.IsValid(&why)) << prefix;
    EXPECT_NE(why.find("--prefix"), std::string::npos) << why;
  }
  for (const char* include : {"gen\"/", "/abs/gen/", "a\\b/", "a\nb/"}) {
    EmitOptions o;
    o.include_prefix = include;
    std::string why;
    EXPECT_FALSE(o.IsValid(&why)) << include;
    EXPECT_NE(why.find("--include-prefix"), std::string::npos) << why;
  }
  EmitOptions ok;
  ok.file_prefix = "fw-1.v_";
  ok.include_prefix = "generated/fdi/";
  std::string why;
  EXPECT_TRUE(ok.IsValid(&why)) << why;
}

TEST_F(EmitterTest, InvalidOptionsThrowBeforeAnythingIsEmitted) {
  EmitOptions o;
  o.name_space = "a::";
  try {
    EmitFdi(set_, config_, o);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("\"a::\" is not a C++ namespace name"), std::string::npos)
        << e.what();
  }
}

TEST_F(EmitterTest, PrefixesNameTheFilesAndTheInclude) {
  EmitOptions o;
  o.file_prefix = "pump7_";
  o.include_prefix = "gen/";
  const EmitSummary sum = EmitFdi(set_, config_, o);
  EXPECT_EQ(sum.files[0].name, "pump7_fdi_tables.h");
  EXPECT_EQ(sum.files[1].name, "pump7_fdi.cc");
  EXPECT_NE(sum.files[1].contents.find("#include \"gen/pump7_fdi_tables.h\""), std::string::npos);
}

// Text from the inputs goes into comments: it must not be able to end them.
TEST_F(EmitterTest, DescriptionsCannotBreakOutOfTheirComment) {
  FdiConfig config = config_;
  config.description = "line one\nint x = 1; // trailing backslash \\";
  const std::string text = FileText(EmitFdi(set_, config), "fdi_tables.h");
  EXPECT_EQ(text.find("\nint x"), std::string::npos);
  EXPECT_EQ(text.find('\\'), std::string::npos);
  EXPECT_NE(text.find("// Configuration: line one int x = 1; // trailing backslash /"),
            std::string::npos);
}

TEST_F(EmitterTest, WriteEmittedCreatesTheFolderAndWritesEveryFile) {
  const fs::path dir =
      fs::temp_directory_path() / ("anfis_codegen_write_" + std::to_string(::getpid())) / "nested";
  const EmitSummary sum = EmitFdi(set_, config_);
  WriteEmitted(sum, dir.string());
  for (const EmittedFile& f : sum.files) EXPECT_EQ(ReadFile((dir / f.name).string()), f.contents);
  fs::remove_all(dir.parent_path());
}

// The pipeline's model errors (FdiObserverSet, before any emission) name the file and the field.
// The C interface (c_interface.h): deterministic, sized from the capacity and rewind of the
// emitter's summary (the sizes the tables header declares), and an error for a summary that is
// not an FDI emission.
TEST_F(EmitterTest, CInterfaceIsSizedFromTheTablesCapacity) {
  EmitOptions options;
  options.file_prefix = "p_";
  const EmitSummary fdi = EmitFdi(set_, config_, options);
  const std::vector<EmittedFile> c = EmitCInterface(fdi, config_, options);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].name, "p_fdi_c.h");
  EXPECT_EQ(c[1].name, "p_fdi_c.cc");
  const std::vector<EmittedFile> again =
      EmitCInterface(EmitFdi(set_, config_, options), config_, options);
  EXPECT_EQ(again[0].contents, c[0].contents);
  EXPECT_EQ(again[1].contents, c[1].contents);
  // The committed observers' largest lag is 3 (x23: h3[k-3]); the header reserves the bound.
  const std::string tables =
      fdi.files[0].name == "p_fdi_tables.h" ? fdi.files[0].contents : fdi.files[1].contents;
  ASSERT_NE(tables.find("ObserverCapacity<7, 63, 9, 3>;"), std::string::npos);
  // The summary carries what the tables header declares.
  EXPECT_EQ(fdi.capacity.inputs, 7u);
  EXPECT_EQ(fdi.capacity.mfs, 63u);
  EXPECT_EQ(fdi.capacity.rules, 9u);
  EXPECT_EQ(fdi.capacity.lag, 3u);
  EXPECT_EQ(fdi.rewind_samples, config_.params.mmo_rewind_samples);
  EXPECT_NE(tables.find("kRewindSamples = " + std::to_string(fdi.rewind_samples) + ";"),
            std::string::npos);
  const std::size_t bytes = StateBytesBound(sizeof(double), 3, config_.params.mmo_rewind_samples);
  EXPECT_NE(c[0].contents.find("#define ANFIS_FDI_STATE_BYTES " + std::to_string(bytes) + "u"),
            std::string::npos)
      << c[0].contents;
  // A longer lag needs more state.
  EXPECT_GT(StateBytesBound(sizeof(double), 4, config_.params.mmo_rewind_samples), bytes);
  EXPECT_LT(StateBytesBound(sizeof(float), 3, config_.params.mmo_rewind_samples), bytes);
  // The C interface takes the sizes from the summary, not from the header text.
  EmitSummary longer = fdi;
  longer.capacity.lag = 4;
  const std::size_t bytes4 = StateBytesBound(sizeof(double), 4, config_.params.mmo_rewind_samples);
  EXPECT_NE(EmitCInterface(longer, config_, options)[0].contents.find(
                "#define ANFIS_FDI_STATE_BYTES " + std::to_string(bytes4) + "u"),
            std::string::npos);

  EXPECT_THROW(EmitCInterface(EmitSummary{}, config_, options), Error);
}

// Every output of the runtime field list with a C name is a member of the C struct and copied.
TEST_F(EmitterTest, CInterfaceListsEveryOutputOfTheFieldList) {
  const EmitSummary fdi = EmitFdi(set_, config_);
  const std::vector<EmittedFile> c = EmitCInterface(fdi, config_, EmitOptions{});
  for (const runtime::FdiOutField& f : runtime::kFdiOutFields) {
    if (f.c_name == nullptr) continue;
    SCOPED_TRACE(f.c_name);
    EXPECT_NE(c[0].contents.find(std::string(" ") + f.c_name), std::string::npos);
    EXPECT_NE(c[1].contents.find(std::string("out->") + f.c_name), std::string::npos);
  }
  EXPECT_NE(c[1].contents.find("out->mmo_f_cm[i][j] = o.mmo[i].f[j];"), std::string::npos)
      << c[1].contents;
}

TEST_F(EmitterTest, MissingOrWrongModelsAreClearErrors) {
  const fs::path dir =
      fs::temp_directory_path() / ("anfis_codegen_bad_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const std::string& name : FdiObserverNames()) {
    if (name != "x21") {
      fs::copy_file(std::string(kModels) + "/" + name + ".json", dir / (name + ".json"));
    }
  }
  try {
    LoadSet(config_, dir.string());
    ADD_FAILURE() << "no error for a missing model";
  } catch (const Error& e) {
    EXPECT_NE(e.where().find("x21.json"), std::string::npos) << e.what();
  }
  // A static model where an observer belongs.
  fs::copy_file("models/examples/static_grid.json", dir / "x21.json");
  try {
    LoadSet(config_, dir.string());
    ADD_FAILURE() << "no error for a static model";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("x21.json: /kind"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("observer"), std::string::npos) << e.what();
  }
  // An observer of another state (x12 estimates h1; x21 must estimate h2).
  fs::copy_file(std::string(kModels) + "/x12.json", dir / "x21.json",
                fs::copy_options::overwrite_existing);
  try {
    LoadSet(config_, dir.string());
    ADD_FAILURE() << "no error for the wrong observer";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("must estimate h2_cm"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace anfis::codegen
