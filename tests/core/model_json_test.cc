// The host ANFIS model (core/model/anfis_model.h) and its JSON file (core/model/model_json.h):
// round trips, byte-identical re-saves, every bad-input case naming its JSON path, atomic saves,
// the example.
#include "anfis/core/model/model_json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "anfis/core/model/anfis_model.h"
#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/random.h"
#include "support/expect_error.h"

namespace anfis {
namespace {

using runtime::MembershipKind;
using runtime::Partition;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

using test::ExpectError;

// A static grid model: 2 inputs with 2 and 3 MFs (Gaussians and bells), scaling, odd doubles.
AnfisModel StaticGrid() {
  AnfisModel m = AnfisModel::Grid({{"level_cm", "", 0}, {"valve_pct", "", 0}}, {2, 3});
  m.set_name("table_fit");
  m.set_output("flow_cm3_s");
  m.set_scaling(0, 30.0, 15.0);
  m.set_scaling(1, 50.0, 1.0 / 3.0);
  m.set_mf(0, 0, MembershipFunction::Gaussian(-1.0, 0.75));
  m.set_mf(0, 1, MembershipFunction::Gaussian(1.0, 0.1));
  m.set_mf(1, 0, MembershipFunction::Bell(2.0, 1.5, -3.0));
  m.set_mf(1, 1, MembershipFunction::Gaussian(0.0, 1e-3));
  m.set_mf(1, 2, MembershipFunction::Bell(0.5, 4.0, 5e-324));
  Random rng(7);
  for (size_t r = 0; r < m.num_rules(); ++r) {
    m.set_consequent(r, {rng.Uniform(-2.0, 2.0), rng.Uniform(-2.0, 2.0)}, rng.Normal());
  }
  m.set_consequent(5, {-0.0, 1e-300}, 1.7976931348623157e308 / 1e10);
  m.mutable_provenance() = nlohmann::json::parse(
      R"({"tool_version": "anfis 0.1.0", "seed": 42, "rmse": 0.125,
          "data": ["data/a.csv", "data/b.csv"], "options": {"epochs": 100, "step": 0.01}})");
  return m;
}

// An observer in the shape of the paper's dedicated observers: scatter, recurrent input, a bell.
AnfisModel ObserverScatter() {
  AnfisModel m = AnfisModel::Scatter(
      {{"h3_cm[k-1]", "h3_cm", 1}, {"u1_pct[k-1]", "u1_pct", 1}, {"self[k-1]", kSelfSignal, 1}}, 5);
  m.set_name("x23");
  m.set_kind(ModelKind::kObserver);
  m.set_output("h2_cm");
  m.set_sample_time_s(1.0);
  m.set_scaling(0, 20.0, 10.0);
  m.set_scaling(1, 50.0, 25.0);
  m.set_scaling(2, 20.0, 10.0);
  Random rng(8);
  for (size_t r = 0; r < 5; ++r) {
    for (size_t i = 0; i < 3; ++i) {
      m.set_mf(i, r, MembershipFunction::Gaussian(rng.Uniform(-2, 2), rng.Uniform(0.3, 1.5)));
    }
    m.set_consequent(r, {rng.Normal(), rng.Normal(), rng.Normal()}, rng.Normal());
  }
  m.set_mf(0, 2, MembershipFunction::Bell(0.8, 2.5, 0.25));
  m.mutable_provenance()["seed"] = 3;
  return m;
}

std::string TempPath(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / "anfis_model_json_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::vector<double> RandomInput(Random& rng, const AnfisModel& m) {
  std::vector<double> x;
  for (size_t i = 0; i < m.num_inputs(); ++i) {
    x.push_back(m.offset(i) + m.scale(i) * rng.Uniform(-2.0, 2.0));
  }
  return x;
}

void ExpectSameBits(double a, double b) {
  EXPECT_EQ(std::signbit(a), std::signbit(b));
  EXPECT_EQ(a, b);
}

void ExpectSameModel(const AnfisModel& a, const AnfisModel& b) {
  EXPECT_EQ(a.name(), b.name());
  EXPECT_EQ(a.kind(), b.kind());
  EXPECT_EQ(a.output(), b.output());
  EXPECT_EQ(a.sample_time_s(), b.sample_time_s());
  EXPECT_EQ(a.partition(), b.partition());
  ASSERT_EQ(a.num_inputs(), b.num_inputs());
  ASSERT_EQ(a.num_rules(), b.num_rules());
  for (size_t i = 0; i < a.num_inputs(); ++i) {
    EXPECT_EQ(a.inputs()[i].name, b.inputs()[i].name);
    EXPECT_EQ(a.inputs()[i].signal, b.inputs()[i].signal);
    EXPECT_EQ(a.inputs()[i].lag, b.inputs()[i].lag);
    ExpectSameBits(a.offset(i), b.offset(i));
    ExpectSameBits(a.scale(i), b.scale(i));
    EXPECT_EQ(a.mf_count(i), b.mf_count(i));
  }
  EXPECT_EQ(a.mf_kinds(), b.mf_kinds());
  ASSERT_EQ(a.mf_params().size(), b.mf_params().size());
  for (size_t k = 0; k < a.mf_params().size(); ++k)
    ExpectSameBits(a.mf_params()[k], b.mf_params()[k]);
  ASSERT_EQ(a.consequents().size(), b.consequents().size());
  for (size_t k = 0; k < a.consequents().size(); ++k) {
    ExpectSameBits(a.consequents()[k], b.consequents()[k]);
  }
  EXPECT_EQ(a.provenance(), b.provenance());
}

TEST(ModelJson, RoundTripKeepsEveryBitAndEveryOutput) {
  Random rng(1);
  for (const AnfisModel& m : {StaticGrid(), ObserverScatter()}) {
    ASSERT_TRUE(m.IsValid(nullptr));
    const std::string text = ModelToJson(m);
    const AnfisModel back = ParseModelJson(text, "m.json");
    ExpectSameModel(m, back);
    for (int k = 0; k < 50; ++k) {
      const std::vector<double> x = RandomInput(rng, m);
      EXPECT_EQ(m.Evaluate(x), back.Evaluate(x));
    }
    EXPECT_EQ(ModelToJson(back), text);
  }
}

TEST(ModelJson, AnInputOutsideThePremisesIsWrittenReadAndChecked) {
  AnfisModel m = ObserverScatter();
  m.mutable_input(1).premise = false;
  EXPECT_NE(m.FindProblem(), std::nullopt);  // its five MFs differ
  EXPECT_EQ(m.FindProblem()->path, "/inputs/1/premise");
  for (size_t r = 0; r < m.num_rules(); ++r) {
    m.set_mf(1, r, MembershipFunction::Gaussian(0.5, 1000.0));
  }
  ASSERT_TRUE(m.IsValid(nullptr));
  const std::string text = ModelToJson(m);
  EXPECT_NE(text.find("\"premise\": false"), std::string::npos);
  EXPECT_EQ(ModelToJson(ObserverScatter()).find("premise"), std::string::npos);  // only when off
  const AnfisModel back = ParseModelJson(text, "m.json");
  EXPECT_FALSE(back.inputs()[1].premise);
  EXPECT_TRUE(back.inputs()[0].premise);
  EXPECT_EQ(ModelToJson(back), text);
  // y is affine in that input: equal steps of u1 give equal steps of y.
  const std::vector<double> lo = {21.0, 10.0, 19.0}, mid = {21.0, 55.0, 19.0},
                            hi = {21.0, 100.0, 19.0};
  EXPECT_NEAR(back.Evaluate(hi) - back.Evaluate(mid), back.Evaluate(mid) - back.Evaluate(lo),
              1e-12);
  // A file whose input outside the premises has differing MFs is refused where it says so.
  nlohmann::ordered_json bad = nlohmann::ordered_json::parse(text);
  bad["rules"][3]["mfs"][1]["c"] = 0.4;
  try {
    ParseModelJson(bad.dump(2), "bad.json");
    FAIL() << "differing MFs on an input outside the premises were accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "bad.json: /inputs/1/premise");
    EXPECT_NE(std::string(e.what_only()).find("rule 3"), std::string::npos) << e.what_only();
  }
  AnfisModel grid = StaticGrid();
  grid.mutable_input(0).premise = false;
  ASSERT_NE(grid.FindProblem(), std::nullopt);
  EXPECT_EQ(grid.FindProblem()->path, "/inputs/0/premise");
}

TEST(ModelJson, SaveLoadSaveIsByteIdentical) {
  const std::string first = TempPath("first.json");
  const std::string second = TempPath("second.json");
  for (const AnfisModel& m : {StaticGrid(), ObserverScatter()}) {
    SaveModel(m, first);
    SaveModel(LoadModel(first), second);
    EXPECT_EQ(ReadFile(first), ReadFile(second));
  }
}

TEST(ModelJson, ProvenanceIsWrittenInKeyOrderWhateverItsOrigin) {
  AnfisModel m = ObserverScatter();
  m.mutable_provenance() = nlohmann::json::object();
  m.mutable_provenance()["zeta"] = 1;
  m.mutable_provenance()["alpha"] = {{"y", 0.1}, {"b", "text"}};
  const std::string text = ModelToJson(m);
  EXPECT_LT(text.find("\"alpha\""), text.find("\"zeta\""));
  EXPECT_LT(text.find("\"b\""), text.find("\"y\""));
  // A hand-written file with keys out of order loads, and its re-save is stable.
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(text);
  j["provenance"] =
      nlohmann::ordered_json::parse(R"({"zeta": 1, "alpha": {"y": 0.1, "b": "text"}})");
  const std::string resaved = ModelToJson(ParseModelJson(j.dump(2), "m.json"));
  EXPECT_EQ(resaved, text);
}

TEST(ModelJson, StaticModelsCarryNoObserverFields) {
  const std::string text = ModelToJson(StaticGrid());
  EXPECT_EQ(text.find("sample_time_s"), std::string::npos);
  EXPECT_EQ(text.find("\"signal\""), std::string::npos);
  EXPECT_EQ(text.find("\"lag\""), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j["kind"], "static");
  EXPECT_EQ(j["partition"], "grid");
  // Grid rules list their MFs, last input fastest: rule 4 of a 2 x 3 grid is (1, 1).
  EXPECT_EQ(j["rules"][4]["mf_indices"], nlohmann::json::parse("[1, 1]"));
  EXPECT_EQ(j["inputs"][1]["mfs"][2]["type"], "gbell");
}

// --- Bad files. Each case mutates a good file and names the place and a word of the message.

std::string GoodObserverText() { return ModelToJson(ObserverScatter()); }
std::string GoodGridText() { return ModelToJson(StaticGrid()); }

using Mutation = void (*)(nlohmann::ordered_json&);

void ExpectBadFile(const std::string& good, Mutation mutate, const std::string& path,
                   const std::string& word) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(good);
  mutate(j);
  const std::string text = j.dump(2);
  ExpectError([&] { ParseModelJson(text, "m.json"); }, "m.json: " + path, word);
}

TEST(ModelJson, MissingFieldsAreNamed) {
  const std::string o = GoodObserverText();
  ExpectBadFile(
      o, [](auto& j) { j["rules"][1].erase("constant"); }, "/rules/1/constant",
      "missing required field");
  ExpectBadFile(
      o, [](auto& j) { j.erase("sample_time_s"); }, "/sample_time_s", "missing");
  ExpectBadFile(
      o, [](auto& j) { j["inputs"][2].erase("lag"); }, "/inputs/2/lag", "missing");
  ExpectBadFile(
      o, [](auto& j) { j["rules"][3]["mfs"][1].erase("sigma"); }, "/rules/3/mfs/1/sigma",
      "missing");
  ExpectBadFile(
      o, [](auto& j) { j.erase("schema"); }, "/schema", "missing");
  ExpectBadFile(
      GoodGridText(), [](auto& j) { j["inputs"][0].erase("mfs"); }, "/inputs/0/mfs", "missing");
}

TEST(ModelJson, NonPositiveWidthsSlopesAndScalesAreNamed) {
  const std::string o = GoodObserverText();
  ExpectBadFile(
      o, [](auto& j) { j["rules"][3]["mfs"][1]["sigma"] = 0.0; }, "/rules/3/mfs/1/sigma",
      "must be > 0");
  ExpectBadFile(
      o, [](auto& j) { j["rules"][3]["mfs"][1]["sigma"] = -2.5; }, "/rules/3/mfs/1/sigma",
      "must be > 0");
  ExpectBadFile(
      o, [](auto& j) { j["rules"][2]["mfs"][0]["b"] = 0.0; }, "/rules/2/mfs/0/b", "must be > 0");
  ExpectBadFile(
      o, [](auto& j) { j["rules"][2]["mfs"][0]["a"] = -1.0; }, "/rules/2/mfs/0/a", "must be > 0");
  ExpectBadFile(
      o, [](auto& j) { j["inputs"][1]["scale"] = 0.0; }, "/inputs/1/scale", "must be > 0");
  ExpectBadFile(
      o, [](auto& j) { j["sample_time_s"] = -1.0; }, "/sample_time_s", "must be > 0");
  ExpectBadFile(
      GoodGridText(), [](auto& j) { j["inputs"][1]["mfs"][1]["sigma"] = 0.0; },
      "/inputs/1/mfs/1/sigma", "must be > 0");
}

TEST(ModelJson, HugeExponentLiteralsAreNotFinite) {
  // nlohmann::json cannot hold 1e999; the literal is found and named by its JSON path.
  const std::string good = GoodObserverText();
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(good);
  j["rules"][3]["mfs"][1]["sigma"] = 123456.0;
  j["rules"][0]["coefficients"][2] = 654321.0;
  j["inputs"][1]["offset"] = 987654.0;
  const std::string text = j.dump(2);
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  ExpectError([&] { ParseModelJson(replace("123456.0", "1e999"), "m.json"); },
              "m.json: /rules/3/mfs/1/sigma", "not a finite");
  ExpectError([&] { ParseModelJson(replace("654321.0", "-1e999"), "m.json"); },
              "m.json: /rules/0/coefficients/2", "not a finite");
  ExpectError([&] { ParseModelJson(replace("987654.0", "4e308"), "m.json"); },
              "m.json: /inputs/1/offset", "not a finite");
}

TEST(ModelJson, WrongArrayLengthsAreNamed) {
  const std::string o = GoodObserverText();
  ExpectBadFile(
      o, [](auto& j) { j["rules"][0]["coefficients"].erase(1); }, "/rules/0/coefficients",
      "expected 3 numbers, found 2");
  ExpectBadFile(
      o, [](auto& j) { j["rules"][4]["coefficients"].push_back(1.0); }, "/rules/4/coefficients",
      "expected 3 numbers, found 4");
  ExpectBadFile(
      o, [](auto& j) { j["rules"][2]["mfs"].erase(2); }, "/rules/2/mfs", "expected 3 MFs");
  ExpectBadFile(
      o, [](auto& j) { j["inputs"] = nlohmann::ordered_json::array(); }, "/inputs", "found 0");
  ExpectBadFile(
      o, [](auto& j) { j["rules"] = nlohmann::ordered_json::array(); }, "/rules",
      "at least one rule");
  const std::string g = GoodGridText();
  ExpectBadFile(
      g, [](auto& j) { j["rules"].erase(5); }, "/rules", "has 6 rules, found 5");
  ExpectBadFile(
      g, [](auto& j) { j["rules"][2]["mf_indices"].erase(1); }, "/rules/2/mf_indices",
      "expected 2 MF indices");
  ExpectBadFile(
      g, [](auto& j) { j["inputs"][0]["mfs"] = nlohmann::ordered_json::array(); }, "/inputs/0/mfs",
      "at least one MF");
}

TEST(ModelJson, GridRuleMfIndicesAreCheckedAndOrdered) {
  const std::string g = GoodGridText();
  ExpectBadFile(
      g, [](auto& j) { j["rules"][4]["mf_indices"][1] = 3; }, "/rules/4/mf_indices/1",
      "outside [0, 2]");
  ExpectBadFile(
      g, [](auto& j) { j["rules"][4]["mf_indices"][0] = -1; }, "/rules/4/mf_indices/0",
      "outside [0, 1]");
  ExpectBadFile(
      g, [](auto& j) { std::swap(j["rules"][1], j["rules"][3]); }, "/rules/1/mf_indices",
      "must use MFs [0, 1]");
}

TEST(ModelJson, UnknownKeysAreRejected) {
  const std::string o = GoodObserverText();
  ExpectBadFile(
      o, [](auto& j) { j["rules"][3]["mfs"][1]["sigmaa"] = 1.0; }, "/rules/3/mfs/1/sigmaa",
      "unknown field");
  ExpectBadFile(
      o, [](auto& j) { j["comment"] = "hi"; }, "/comment", "unknown field");
  ExpectBadFile(
      o, [](auto& j) { j["inputs"][0]["mfs"] = nlohmann::ordered_json::array(); }, "/inputs/0/mfs",
      "unknown field");
  ExpectBadFile(
      o,
      [](auto& j) {
        j["rules"][0]["mf_indices"] = {0, 0, 0};
      },
      "/rules/0/mf_indices", "unknown field");
  const std::string g = GoodGridText();
  ExpectBadFile(
      g, [](auto& j) { j["sample_time_s"] = 1.0; }, "/sample_time_s", "unknown field");
  ExpectBadFile(
      g, [](auto& j) { j["inputs"][1]["lag"] = 1; }, "/inputs/1/lag", "unknown field");
  ExpectBadFile(
      g, [](auto& j) { j["inputs"][1]["mfs"][0]["sigma"] = 1.0; }, "/inputs/1/mfs/0/sigma",
      "unknown field");  // a bell has a, b, c
}

TEST(ModelJson, WrongSchemaKindTypeAndValuesAreNamed) {
  const std::string o = GoodObserverText();
  ExpectBadFile(
      o, [](auto& j) { j["schema"] = "anfis.model/2"; }, "/schema",
      "unsupported schema \"anfis.model/2\"");
  ExpectBadFile(
      o, [](auto& j) { j["kind"] = "dynamic"; }, "/kind", "not one of");
  ExpectBadFile(
      o, [](auto& j) { j["partition"] = "tree"; }, "/partition", "not one of");
  ExpectBadFile(
      o, [](auto& j) { j["rules"][1]["mfs"][2]["type"] = "triangle"; }, "/rules/1/mfs/2/type",
      "not one of");
  ExpectBadFile(
      o, [](auto& j) { j["inputs"][0]["lag"] = "1"; }, "/inputs/0/lag", "expected an integer");
  ExpectBadFile(
      o, [](auto& j) { j["inputs"][0]["lag"] = 1.5; }, "/inputs/0/lag", "expected an integer");
  ExpectBadFile(
      o, [](auto& j) { j["inputs"][0]["lag"] = -1; }, "/inputs/0/lag", "outside");
  ExpectBadFile(
      o, [](auto& j) { j["rules"][0]["constant"] = "0"; }, "/rules/0/constant",
      "expected a number");
  ExpectBadFile(
      o, [](auto& j) { j["provenance"] = 3; }, "/provenance", "expected an object");
  // Checks across fields.
  ExpectBadFile(
      o, [](auto& j) { j["inputs"][2]["lag"] = 0; }, "/inputs/2/lag",
      "recurrent input needs lag >= 1");
  ExpectBadFile(
      o, [](auto& j) { j["inputs"][1]["name"] = "h3_cm[k-1]"; }, "/inputs/1/name",
      "duplicate input name");
  ExpectBadFile(
      o, [](auto& j) { j["inputs"][1]["signal"] = "h3_cm"; }, "/inputs/1",
      "duplicate regressor h3_cm lag 1");
  ExpectBadFile(
      o, [](auto& j) { j["name"] = ""; }, "/name", "must not be empty");
  ExpectBadFile(
      o, [](auto& j) { j["output"] = "self"; }, "/output", "recurrent");
}

// Line of the first occurrence of `needle` in `text`, counted independently of the parser.
int LineOf(const std::string& text, const std::string& needle) {
  const size_t at = text.find(needle);
  int line = 1;
  for (size_t i = 0; i < at; ++i) line += text[i] == '\n';
  return line;
}

TEST(ModelJson, SyntaxErrorsNameLineAndColumn) {
  std::string text = GoodObserverText();
  const std::string field = "\"kind\": \"observer\",";
  text.replace(text.find(field), field.size(), "\"kind\": \"observer\"");  // drop the comma
  const int line = LineOf(text, "\"output\"");
  try {
    ParseModelJson(text, "m.json");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().rfind("m.json:" + std::to_string(line) + ":", 0), 0u) << e.where();
    EXPECT_NE(e.what_only().find("invalid JSON"), std::string::npos);
  }
  const std::string truncated = GoodObserverText().substr(0, 200);
  ExpectError([&] { ParseModelJson(truncated, "m.json"); },
              "m.json:" + std::to_string(LineOf(truncated + "\x01", "\x01")) + ":" +
                  std::to_string(truncated.size() - truncated.rfind('\n')),
              "invalid JSON");
  ExpectError([&] { ParseModelJson("", "m.json"); }, "m.json:1:1", "invalid JSON");
  ExpectError([&] { ParseModelJson("[1, 2]", "m.json"); }, "m.json: (root)", "expected an object");
}

TEST(ModelJson, MissingFileIsAnError) {
  EXPECT_THROW(LoadModel(TempPath("does_not_exist.json")), Error);
}

// --- In-memory validation uses the same paths as the file.

TEST(AnfisModel, ValidationNamesTheFilePathOfTheFirstProblem) {
  auto problem = [](const AnfisModel& m) {
    const auto p = m.FindProblem();
    return p ? p->path + ": " + p->what : std::string("ok");
  };
  AnfisModel grid = StaticGrid();
  EXPECT_EQ(problem(grid), "ok");
  grid.set_mf(1, 2, MembershipFunction::Gaussian(0.0, -1.0));
  EXPECT_EQ(problem(grid), "/inputs/1/mfs/2/sigma: must be > 0, found -1.0");
  std::string error;
  EXPECT_FALSE(grid.IsValid(&error));
  EXPECT_EQ(error, "/inputs/1/mfs/2/sigma: must be > 0, found -1.0");
  ExpectError([&] { grid.Validate(); }, "/inputs/1/mfs/2/sigma", "must be > 0");

  AnfisModel obs = ObserverScatter();
  obs.set_mf(1, 3, MembershipFunction::Gaussian(kNaN, 1.0));
  EXPECT_EQ(problem(obs), "/rules/3/mfs/1/c: must be finite, found nan");
  obs = ObserverScatter();
  obs.set_mf(0, 4, MembershipFunction::Bell(1.0, 0.0, 0.0));
  EXPECT_EQ(problem(obs), "/rules/4/mfs/0/b: must be > 0, found 0.0");
  obs = ObserverScatter();
  obs.set_consequent(2, {1.0, kInf, 0.0}, 0.0);
  EXPECT_EQ(problem(obs), "/rules/2/coefficients/1: must be finite, found inf");
  obs = ObserverScatter();
  obs.set_scaling(2, 0.0, 0.0);
  EXPECT_EQ(problem(obs), "/inputs/2/scale: must be > 0, found 0.0");
  obs = ObserverScatter();
  obs.mutable_provenance()["fit"]["rmse/cm"] = kNaN;
  EXPECT_EQ(problem(obs), "/provenance/fit/rmse~1cm: must be finite, found nan");
  obs = ObserverScatter();
  obs.set_sample_time_s(0.0);
  EXPECT_EQ(problem(obs), "/sample_time_s: must be > 0, found 0.0");
  obs = ObserverScatter();
  obs.mutable_input(0).lag = kMaxObserverLag + 1;
  EXPECT_NE(problem(obs).find("/inputs/0/lag: "), std::string::npos);
  AnfisModel stat = StaticGrid();
  stat.mutable_input(0).signal = "h1_cm";
  EXPECT_EQ(problem(stat), "/inputs/0/signal: a static model's inputs have no signal");
  stat = StaticGrid();
  stat.mutable_mf_params()[runtime::kMfShape] = 1.0;  // MF 0 is a Gaussian
  EXPECT_NE(problem(stat).find("/inputs/0/mfs/0: a Gaussian has no shape"), std::string::npos);
  stat = StaticGrid();
  stat.set_sample_time_s(1.0);
  EXPECT_NE(problem(stat).find("/sample_time_s: a static model has no sample time"),
            std::string::npos);
}

TEST(AnfisModel, HostAndRuntimeValidationAgree) {
  for (AnfisModel m : {StaticGrid(), ObserverScatter()}) {
    EXPECT_EQ(runtime::ValidateSugenoView(m.View()), runtime::SugenoStatus::kOk);
    m.mutable_mf_params()[runtime::kMfWidth] = 0.0;
    EXPECT_FALSE(m.IsValid(nullptr));
    EXPECT_EQ(runtime::ValidateSugenoView(m.View()), runtime::SugenoStatus::kInvalidModel);
  }
}

TEST(AnfisModel, EvaluateRunsTheRuntimeForwardPass) {
  // A two-rule scatter model evaluated by hand with eqs. (11)-(15).
  AnfisModel m = AnfisModel::Scatter({{"x", "", 0}, {"y", "", 0}}, 2);
  m.set_name("two_rules");
  m.set_output("f");
  m.set_scaling(1, 10.0, 2.0);
  m.set_mf(0, 0, MembershipFunction::Gaussian(0.0, 1.0));
  m.set_mf(1, 0, MembershipFunction::Gaussian(0.0, 2.0));
  m.set_mf(0, 1, MembershipFunction::Gaussian(1.0, 0.5));
  m.set_mf(1, 1, MembershipFunction::Bell(1.0, 2.0, 1.0));
  m.set_consequent(0, {1.0, 2.0}, 3.0);
  m.set_consequent(1, {-1.0, 0.5}, 0.0);
  const double x = 0.4, y = 11.0, zy = (y - 10.0) / 2.0;
  const double w1 = std::exp(-0.5 * x * x) * std::exp(-0.5 * zy * zy / 4.0);
  const double w2 = std::exp(-0.5 * (x - 1.0) * (x - 1.0) / 0.25) *
                    (1.0 / (1.0 + std::pow(std::fabs(zy - 1.0), 4.0)));
  const double f1 = x + 2.0 * zy + 3.0, f2 = -x + 0.5 * zy;
  EXPECT_NEAR(m.Evaluate({x, y}), (w1 * f1 + w2 * f2) / (w1 + w2), 1e-14);
  const std::vector<double> wbar = m.NormalizedFiringStrengths({x, y});
  ASSERT_EQ(wbar.size(), 2u);
  EXPECT_NEAR(wbar[0], w1 / (w1 + w2), 1e-15);
  EXPECT_NEAR(wbar[1], w2 / (w1 + w2), 1e-15);

  ExpectError([&] { m.Evaluate({1.0}); }, "two_rules", "expected 2 inputs, found 1");
  ExpectError([&] { m.Evaluate({1.0, kNaN}); }, "two_rules", "input 1 (y) is not finite");
  EXPECT_TRUE(std::isfinite(m.Evaluate({1e300, -1e300})));
}

TEST(AnfisModel, GridAndScatterShapes) {
  const AnfisModel g = AnfisModel::Grid({{"a", "", 0}, {"b", "", 0}, {"c", "", 0}}, {2, 3, 2});
  EXPECT_EQ(g.num_rules(), 12u);
  EXPECT_EQ(g.num_mfs(), 7u);
  EXPECT_EQ(g.RuleMf(7, 0), 1u);  // 7 = (1 * 3 + 0) * 2 + 1
  EXPECT_EQ(g.RuleMf(7, 1), 0u);
  EXPECT_EQ(g.RuleMf(7, 2), 1u);
  const AnfisModel s = AnfisModel::Scatter({{"a", "", 0}, {"b", "", 0}}, 4);
  EXPECT_EQ(s.num_mfs(), 8u);
  EXPECT_EQ(s.RuleMf(3, 1), 3u);
  EXPECT_THROW(AnfisModel::Grid({{"a", "", 0}}, {0}), Error);
  EXPECT_THROW(AnfisModel::Grid({{"a", "", 0}}, {2, 2}), Error);
  EXPECT_THROW(AnfisModel::Scatter({}, 3), Error);
  EXPECT_THROW(AnfisModel::Scatter({{"a", "", 0}}, 0), Error);
}

// --- Saving.

TEST(ModelJson, FailedSaveLeavesTheExistingFileUntouched) {
  const std::string path = TempPath("keep.json");
  SaveModel(ObserverScatter(), path);
  const std::string before = ReadFile(path);
  AnfisModel bad = ObserverScatter();
  bad.set_mf(1, 3, MembershipFunction::Gaussian(0.0, 0.0));
  ExpectError([&] { SaveModel(bad, path); }, path + ": /rules/3/mfs/1/sigma", "must be > 0");
  EXPECT_EQ(ReadFile(path), before);
  // No temporary file is left beside it.
  size_t files = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::filesystem::path(path).parent_path())) {
    files += entry.path().filename().string().rfind("keep.json", 0) == 0;
  }
  EXPECT_EQ(files, 1u);
  // An unwritable place is an error too, naming the path.
  const std::string nowhere = TempPath("no_such_dir/m.json");
  EXPECT_THROW(SaveModel(ObserverScatter(), nowhere), Error);
  EXPECT_FALSE(std::filesystem::exists(nowhere));
}

// --- The committed example: the paper's x32 observer shape with Table IV's MFs.

TEST(ModelJson, ExampleObserverLoadsAndEvaluates) {
  const std::string path = "models/examples/x32_observer.json";
  const AnfisModel m = LoadModel(path);
  EXPECT_EQ(m.name(), "x32");
  EXPECT_EQ(m.kind(), ModelKind::kObserver);
  EXPECT_EQ(m.output(), "h3_cm");
  EXPECT_EQ(m.sample_time_s(), 1.0);
  EXPECT_EQ(m.partition(), Partition::kScatter);
  ASSERT_EQ(m.num_inputs(), 3u);
  EXPECT_EQ(m.num_rules(), 9u);  // Table III: 9 MFs per input for x32
  EXPECT_EQ(m.inputs()[1].signal, kSelfSignal);
  EXPECT_EQ(m.inputs()[1].lag, 1);
  // Table IV, rows 1 and 9.
  EXPECT_EQ(m.mf(0, 0).centre, 14.98);
  EXPECT_EQ(m.mf(0, 0).width, 12.26);
  EXPECT_EQ(m.mf(1, 8).centre, 9.716);
  EXPECT_EQ(m.mf(2, 8).width, 16.72);
  // The file is in canonical form: re-saving it reproduces it byte for byte.
  EXPECT_EQ(ModelToJson(m), ReadFile(path));
  // The output at an operating point, by eqs. (11)-(15) written out.
  const std::vector<double> x = {30.0, 5.0, 40.0};
  double num = 0.0, den = 0.0;
  for (size_t r = 0; r < 9; ++r) {
    double w = 1.0, f = m.constant(r);
    for (size_t i = 0; i < 3; ++i) {
      const MembershipFunction mf = m.mf(i, r);
      const double d = (x[i] - mf.centre) / mf.width;
      w *= std::exp(-0.5 * d * d);
      f += m.coefficient(r, i) * x[i];
    }
    num += w * f;
    den += w;
  }
  EXPECT_NEAR(m.Evaluate(x), num / den, 1e-12);
}

TEST(ModelJson, EveryExampleModelIsCanonicalAndEvaluates) {
  size_t count = 0;
  for (const auto& entry : std::filesystem::directory_iterator("models/examples")) {
    if (entry.path().extension() != ".json") continue;
    ++count;
    const std::string path = entry.path().string();
    const AnfisModel m = LoadModel(path);
    EXPECT_EQ(ModelToJson(m), ReadFile(path)) << path;
    std::vector<double> x;
    for (size_t i = 0; i < m.num_inputs(); ++i) x.push_back(m.offset(i) + m.scale(i));
    EXPECT_TRUE(std::isfinite(m.Evaluate(x))) << path;
  }
  EXPECT_GE(count, 2u);
}

}  // namespace
}  // namespace anfis
