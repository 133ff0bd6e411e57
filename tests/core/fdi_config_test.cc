// The FDI configuration file (core/fdi/fdi_config.h, schema anfis.fdi/1) and the host observer set
// (core/fdi/fdi_observers.h): a round trip that keeps every field and re-serialises byte for byte,
// bad input rejected with the JSON pointer of the problem, and the observer checks (missing
// file, static model, wrong level, foreign sensor, lag-0 input, sample time) naming the file.
#include "anfis/core/fdi/fdi_config.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "anfis/core/fdi/fdi_observers.h"
#include "anfis/core/model/anfis_model.h"
#include "anfis/core/model/model_json.h"
#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/json_cursor.h"

namespace anfis {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

constexpr char kCommitted[] = "models/fdi.json";
constexpr char kObservers[] = "models/observers";

void ExpectSameController(const runtime::StateFeedbackConfig<double>& a,
                          const runtime::StateFeedbackConfig<double>& b, const char* which) {
  SCOPED_TRACE(which);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(a.gains.k[i], b.gains.k[i]);
  EXPECT_EQ(a.gains.k_i, b.gains.k_i);
  EXPECT_EQ(a.sample_time_s, b.sample_time_s);
  EXPECT_EQ(a.u_min_pct, b.u_min_pct);
  EXPECT_EQ(a.u_max_pct, b.u_max_pct);
  EXPECT_EQ(a.tracking_time_s, b.tracking_time_s);
}

// Every field, compared exactly: the file form prints doubles so that they read back to the
// same bits.
void ExpectSameConfig(const FdiConfig& a, const FdiConfig& b) {
  EXPECT_EQ(a.description, b.description);
  EXPECT_EQ(a.sample_time_s, b.sample_time_s);
  EXPECT_EQ(a.band_min_cm, b.band_min_cm);
  EXPECT_EQ(a.band_max_cm, b.band_max_cm);
  const runtime::FdiParameters<double>& p = a.params;
  const runtime::FdiParameters<double>& q = b.params;
  for (int i = 0; i < 3; ++i) {
    for (int m = 0; m < 3; ++m) {
      EXPECT_EQ(p.sensor_alarms.threshold[i][m], q.sensor_alarms.threshold[i][m]) << i << m;
    }
  }
  EXPECT_EQ(p.sensor_alarms.persistence, q.sensor_alarms.persistence);
  EXPECT_EQ(p.sensor_alarms.hold_off, q.sensor_alarms.hold_off);
  EXPECT_EQ(p.actuator.eta_a_threshold, q.actuator.eta_a_threshold);
  EXPECT_EQ(p.actuator.persistence, q.actuator.persistence);
  EXPECT_EQ(p.actuator.hold_off, q.actuator.hold_off);
  EXPECT_EQ(p.rearm_samples, q.rearm_samples);
  EXPECT_EQ(p.detection, q.detection);
  EXPECT_EQ(p.onset_fraction, q.onset_fraction);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(p.mmo_observer[i], q.mmo_observer[i]) << i;
    EXPECT_EQ(p.mmo_thresholds[i].gamma_a, q.mmo_thresholds[i].gamma_a) << i;
    EXPECT_EQ(p.mmo_thresholds[i].gamma_b, q.mmo_thresholds[i].gamma_b) << i;
    EXPECT_EQ(p.mmo_thresholds[i].gamma_c, q.mmo_thresholds[i].gamma_c) << i;
    EXPECT_EQ(p.mmo_thresholds[i].gamma_u, q.mmo_thresholds[i].gamma_u) << i;
  }
  EXPECT_EQ(p.mmo_offset_correction, q.mmo_offset_correction);
  EXPECT_EQ(p.mmo_elimination, q.mmo_elimination);
  EXPECT_EQ(p.c_min_move_pct, q.c_min_move_pct);
  EXPECT_EQ(p.c_min_control_error_cm, q.c_min_control_error_cm);
  EXPECT_EQ(p.mmo_separation_cm, q.mmo_separation_cm);
  EXPECT_EQ(p.fu_mode, q.fu_mode);
  EXPECT_EQ(p.exclusive, q.exclusive);
  EXPECT_EQ(p.live_zero_enabled, q.live_zero_enabled);
  EXPECT_EQ(p.live_zero.live_zero_ma, q.live_zero.live_zero_ma);
  EXPECT_EQ(p.live_zero.persistence, q.live_zero.persistence);
  EXPECT_EQ(p.confirmation.persistence, q.confirmation.persistence);
  EXPECT_EQ(p.confirmation.hold_off, q.confirmation.hold_off);
  EXPECT_EQ(p.confirmation.required_mmos, q.confirmation.required_mmos);
  EXPECT_EQ(p.mmo_rewind_samples, q.mmo_rewind_samples);
  ExpectSameController(p.u1_control, q.u1_control, "u1");
  ExpectSameController(p.u2_control, q.u2_control, "u2");
  EXPECT_EQ(p.u2_held_pct, q.u2_held_pct);
  EXPECT_EQ(p.reconfigure_on_alarm, q.reconfigure_on_alarm);
  EXPECT_EQ(p.sensor_reconfiguration, q.sensor_reconfiguration);
  EXPECT_EQ(a.calibration, b.calibration);
}

TEST(FdiConfigTest, CommittedFileRoundTripsFieldByFieldAndByteForByte) {
  const FdiConfig c = LoadFdiConfig(kCommitted);
  EXPECT_EQ(c.source, kCommitted);
  const std::string text = DumpJson(FdiConfigJson(c));
  const FdiConfig back = ParseFdiConfig(text, "round-trip");
  EXPECT_EQ(back.source, "round-trip");
  ExpectSameConfig(c, back);
  EXPECT_EQ(DumpJson(FdiConfigJson(back)), text);
}

// Every enum and switch away from the committed values, odd doubles and large counts: the
// round trip must not depend on defaults.
TEST(FdiConfigTest, NonDefaultConfigRoundTrips) {
  FdiConfig c = LoadFdiConfig(kCommitted);
  runtime::FdiParameters<double>& p = c.params;
  c.description = "odd values \"quoted\" / \\ \xc3\xa9";
  c.sample_time_s = 0.1;
  c.band_min_cm = -3.25;
  c.band_max_cm = 61.0 / 3.0;
  p.sensor_alarms.threshold[2][1] = 1e-300;
  p.sensor_alarms.persistence = 0xffffffffu;
  p.sensor_alarms.hold_off = 0;
  p.actuator.eta_a_threshold = 6000;
  p.detection = runtime::DetectionFunction::kPaper;
  p.onset_fraction = 1.0 / 7.0;
  p.rearm_samples = 0;
  p.mmo_observer[0] = runtime::kX32;
  p.mmo_observer[1] = runtime::kX21;
  p.mmo_observer[2] = runtime::kX13;
  p.mmo_thresholds[1] = {0.1, 0.2, 0.3, 0.1 + 0.2};
  p.fu_mode = runtime::FuMode::kPaper;
  p.exclusive = false;
  p.mmo_offset_correction = false;
  p.mmo_elimination = !p.mmo_elimination;
  p.c_min_move_pct = 100.0 / 3.0;
  p.c_min_control_error_cm = 0.1 + 0.7;
  p.mmo_separation_cm = 0.3 - 0.1;
  p.mmo_rewind_samples = static_cast<std::uint32_t>(kFdiMaxRewindSamples);
  p.live_zero_enabled = false;
  p.live_zero.live_zero_ma = 4.0;
  p.live_zero.persistence = 7;
  p.confirmation.persistence = 11;
  p.confirmation.hold_off = 13;
  p.confirmation.required_mmos = p.confirmation.required_mmos == 1 ? 3 : 1;
  p.u1_control.u_min_pct = 5;
  p.u1_control.u_max_pct = 95.5;
  p.u1_control.tracking_time_s = 12.5;
  p.u2_control.gains.k_i = -0.0;
  p.u2_held_pct = 0;
  p.reconfigure_on_alarm = false;
  p.sensor_reconfiguration = false;
  c.calibration = nlohmann::json{{"note", "kept as is"}, {"runs", {1, 2.5, -3}}};
  // The controllers' sample time is the file's: set it the way the parser will.
  p.u1_control.sample_time_s = c.sample_time_s;
  p.u2_control.sample_time_s = c.sample_time_s;

  const std::string text = DumpJson(FdiConfigJson(c));
  const FdiConfig back = ParseFdiConfig(text, "odd.json");
  ExpectSameConfig(c, back);
  EXPECT_EQ(DumpJson(FdiConfigJson(back)), text);
  EXPECT_NE(text, DumpJson(FdiConfigJson(LoadFdiConfig(kCommitted))));
}

// The committed configuration names one-step predictors and keeps them through a round trip,
// byte for byte.
TEST(FdiConfigTest, OneStepPredictorsRoundTrip) {
  const char* path = kCommitted;
  const FdiConfig c = LoadFdiConfig(path);
  EXPECT_EQ(c.one_step_predictors, (std::vector<int>{runtime::kX12, runtime::kX13}));
  const std::string text = DumpJson(FdiConfigJson(c));
  EXPECT_EQ(text, ReadFile(path));
  EXPECT_EQ(ParseFdiConfig(text, "back.json").one_step_predictors, c.one_step_predictors);
  // Not written when empty: the free-run variant has no such key.
  FdiConfig none = c;
  none.one_step_predictors.clear();
  EXPECT_EQ(DumpJson(FdiConfigJson(none)).find("one_step_predictors"), std::string::npos);
  EXPECT_EQ(ReadFile("models/fdi-variants/free-run.json").find("one_step_predictors"),
            std::string::npos);
}

TEST(FdiConfigTest, SaveWritesTheCanonicalForm) {
  const fs::path dir =
      fs::temp_directory_path() / ("anfis_fdi_config_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const FdiConfig c = LoadFdiConfig(kCommitted);
  const std::string path = (dir / "fdi.json").string();
  SaveFdiConfig(c, path);
  EXPECT_EQ(ReadFile(path), DumpJson(FdiConfigJson(c)));
  ExpectSameConfig(LoadFdiConfig(path), c);
  fs::remove_all(dir);
}

// Load -> save of the committed file gives its very bytes.
TEST(FdiConfigTest, SavingTheCommittedFileRewritesItByteForByte) {
  const fs::path dir =
      fs::temp_directory_path() / ("anfis_fdi_config_bytes_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "fdi.json").string();
  SaveFdiConfig(LoadFdiConfig(kCommitted), path);
  EXPECT_EQ(ReadFile(path), ReadFile(kCommitted));
  fs::remove_all(dir);
}

// The committed file, edited at one JSON pointer, must fail there.
struct BadCase {
  const char* name;
  std::function<void(ordered_json*)> edit;
  const char* where;  // the Error's where(), after "bad.json: "
  const char* what;   // a part of the message
};

ordered_json CommittedJson() { return ordered_json::parse(ReadFile(kCommitted)); }

void ExpectRejected(const BadCase& c) {
  SCOPED_TRACE(c.name);
  ordered_json j = CommittedJson();
  c.edit(&j);
  try {
    ParseFdiConfig(j.dump(2), "bad.json");
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), std::string("bad.json: ") + c.where) << e.what();
    EXPECT_NE(e.what_only().find(c.what), std::string::npos) << e.what();
  }
}

TEST(FdiConfigTest, BadInputNamesTheJsonPointer) {
  const BadCase cases[] = {
      {"wrong schema", [](ordered_json* j) { (*j)["schema"] = "anfis.fdi/2"; }, "/schema",
       "anfis.fdi/1"},
      {"unknown top-level key", [](ordered_json* j) { (*j)["thresholds"] = 1; }, "/thresholds", ""},
      {"unknown nested key", [](ordered_json* j) { (*j)["mmo"]["gamma"] = 1; }, "/mmo/gamma", ""},
      {"unknown controller key", [](ordered_json* j) { (*j)["control"]["u2"]["kp"] = 1; },
       "/control/u2/kp", ""},
      {"missing thresholds row",
       [](ordered_json* j) { (*j)["sensor_alarms"]["thresholds"].erase(2); },
       "/sensor_alarms/thresholds", "3 rows"},
      {"short thresholds row",
       [](ordered_json* j) { (*j)["sensor_alarms"]["thresholds"][1].erase(0); },
       "/sensor_alarms/thresholds/1", "3 thresholds"},
      {"zero sensor threshold",
       [](ordered_json* j) { (*j)["sensor_alarms"]["thresholds"][1][2] = 0; },
       "/sensor_alarms/thresholds/1/2", "> 0"},
      {"negative detection threshold",
       [](ordered_json* j) { (*j)["actuator_detection"]["eta_a_threshold"] = -1; },
       "/actuator_detection/eta_a_threshold", "> 0"},
      {"zero MMO threshold", [](ordered_json* j) { (*j)["mmo"]["thresholds_cm"][1]["b"] = 0; },
       "/mmo/thresholds_cm/1/b", "> 0"},
      {"negative MMO threshold",
       [](ordered_json* j) { (*j)["mmo"]["thresholds_cm"][2]["u"] = -0.5; },
       "/mmo/thresholds_cm/2/u", "> 0"},
      {"missing MMO threshold", [](ordered_json* j) { (*j)["mmo"]["thresholds_cm"][0].erase("c"); },
       "/mmo/thresholds_cm/0/c", "missing"},
      {"unknown observer", [](ordered_json* j) { (*j)["mmo"]["observers"][2] = "x33"; },
       "/mmo/observers/2", "x33"},
      {"repeated MMO observer", [](ordered_json* j) { (*j)["mmo"]["observers"][2] = "x12"; },
       "/mmo/observers/2", "already MMO 1"},
      {"two MMOs", [](ordered_json* j) { (*j)["mmo"]["observers"].erase(2); }, "/mmo/observers",
       "3 observers"},
      {"f_u mode", [](ordered_json* j) { (*j)["mmo"]["f_u"] = "both"; }, "/mmo/f_u", "both"},
      {"C move above 100 %", [](ordered_json* j) { (*j)["mmo"]["c_min_move_pct"] = 101; },
       "/mmo/c_min_move_pct", "outside"},
      {"negative C control error",
       [](ordered_json* j) { (*j)["mmo"]["c_min_control_error_cm"] = -1; },
       "/mmo/c_min_control_error_cm", ">= 0"},
      {"negative separation", [](ordered_json* j) { (*j)["mmo"]["separation_cm"] = -0.1; },
       "/mmo/separation_cm", ">= 0"},
      {"separation not a number", [](ordered_json* j) { (*j)["mmo"]["separation_cm"] = "wide"; },
       "/mmo/separation_cm", "number"},
      {"detection function",
       [](ordered_json* j) { (*j)["actuator_detection"]["function"] = "eta_b"; },
       "/actuator_detection/function", "eta_b"},
      {"live zero above 4 mA", [](ordered_json* j) { (*j)["live_zero"]["threshold_ma"] = 4.5; },
       "/live_zero/threshold_ma", "outside"},
      {"negative live zero", [](ordered_json* j) { (*j)["live_zero"]["threshold_ma"] = -0.1; },
       "/live_zero/threshold_ma", "outside"},
      {"u_min above u_max",
       [](ordered_json* j) {
         (*j)["control"]["u2"]["u_min_pct"] = 60;
         (*j)["control"]["u2"]["u_max_pct"] = 40;
       },
       "/control/u2/u_max_pct", "u_min_pct"},
      {"u_min equal to u_max",
       [](ordered_json* j) {
         (*j)["control"]["u1"]["u_min_pct"] = 50;
         (*j)["control"]["u1"]["u_max_pct"] = 50;
       },
       "/control/u1/u_max_pct", "u_min_pct"},
      {"rewind above the limit", [](ordered_json* j) { (*j)["mmo"]["rewind_samples"] = 601; },
       "/mmo/rewind_samples", "600"},
      {"negative rewind", [](ordered_json* j) { (*j)["mmo"]["rewind_samples"] = -1; },
       "/mmo/rewind_samples", "outside"},
      {"fractional count",
       [](ordered_json* j) { (*j)["confirmation"]["persistence_samples"] = 2.5; },
       "/confirmation/persistence_samples", "integer"},
      {"missing count", [](ordered_json* j) { (*j)["confirmation"].erase("hold_off_samples"); },
       "/confirmation/hold_off_samples", "missing"},
      {"no MMO required", [](ordered_json* j) { (*j)["confirmation"]["required_mmos"] = 0; },
       "/confirmation/required_mmos", "outside"},
      {"four MMOs required", [](ordered_json* j) { (*j)["confirmation"]["required_mmos"] = 4; },
       "/confirmation/required_mmos", "outside"},
      {"zero sample time", [](ordered_json* j) { (*j)["sample_time_s"] = 0; }, "/sample_time_s",
       "> 0"},
      {"empty band",
       [](ordered_json* j) {
         (*j)["band_cm"] = {70, -10};
       },
       "/band_cm", "min < max"},
      {"onset fraction above 1",
       [](ordered_json* j) { (*j)["actuator_detection"]["onset_fraction"] = 1.5; },
       "/actuator_detection/onset_fraction", "outside"},
      {"calibration not an object", [](ordered_json* j) { (*j)["calibration"] = 3; },
       "/calibration", "object"},
      {"one-step predictors without a one-step form",
       [](ordered_json* j) {
         (*j)["actuator_detection"]["function"] = "tank1_residual";
         (*j)["mmo"]["form"] = "free_run";
       },
       "/one_step_predictors", "one-step forms only"},
      {"unknown one-step predictor",
       [](ordered_json* j) {
         (*j)["actuator_detection"]["function"] = "one_step";
         (*j)["one_step_predictors"] = {"x12", "x33"};
       },
       "/one_step_predictors/1", "x33"},
      {"one-step predictors out of order",
       [](ordered_json* j) {
         (*j)["mmo"]["form"] = "one_step";
         (*j)["one_step_predictors"] = {"x13", "x12"};
       },
       "/one_step_predictors/1", "once, in the order"},
      {"one-step predictors not a list",
       [](ordered_json* j) {
         (*j)["mmo"]["form"] = "one_step";
         (*j)["one_step_predictors"] = "x12";
       },
       "/one_step_predictors", "array"},
  };
  for (const BadCase& c : cases) ExpectRejected(c);
}

// Values the runtime once clamped silently (persistence 0 as 1, a hold-off of 2^32 - 1 as
// 2^32 - 2, required_mmos into 1 ... 3) are refused with their JSON pointer.
TEST(FdiConfigTest, FormerlyClampedValuesAreRefused) {
  const BadCase cases[] = {
      {"sensor persistence 0",
       [](ordered_json* j) { (*j)["sensor_alarms"]["persistence_samples"] = 0; },
       "/sensor_alarms/persistence_samples", "outside [1, 4294967295]"},
      {"actuator persistence 0",
       [](ordered_json* j) { (*j)["actuator_detection"]["persistence_samples"] = 0; },
       "/actuator_detection/persistence_samples", "outside"},
      {"live zero persistence 0",
       [](ordered_json* j) { (*j)["live_zero"]["persistence_samples"] = 0; },
       "/live_zero/persistence_samples", "outside"},
      {"confirmation persistence 0",
       [](ordered_json* j) { (*j)["confirmation"]["persistence_samples"] = 0; },
       "/confirmation/persistence_samples", "outside"},
      {"sensor hold-off 2^32 - 1",
       [](ordered_json* j) { (*j)["sensor_alarms"]["hold_off_samples"] = 0xffffffffu; },
       "/sensor_alarms/hold_off_samples", "outside [0, 4294967294]"},
      {"actuator hold-off 2^32 - 1",
       [](ordered_json* j) { (*j)["actuator_detection"]["hold_off_samples"] = 0xffffffffu; },
       "/actuator_detection/hold_off_samples", "outside"},
      {"confirmation hold-off 2^32 - 1",
       [](ordered_json* j) { (*j)["confirmation"]["hold_off_samples"] = 0xffffffffu; },
       "/confirmation/hold_off_samples", "outside"},
      {"u2 held above 100 %", [](ordered_json* j) { (*j)["control"]["u2_held_pct"] = 101; },
       "/control/u2_held_pct", "outside"},
  };
  for (const BadCase& c : cases) ExpectRejected(c);
  ordered_json j = CommittedJson();
  j["confirmation"]["hold_off_samples"] = 0xfffffffeu;
  j["sensor_alarms"]["persistence_samples"] = 1;
  const FdiConfig c = ParseFdiConfig(j.dump(), "limits.json");
  EXPECT_EQ(c.params.confirmation.hold_off, 0xfffffffeu);
  EXPECT_EQ(c.params.sensor_alarms.persistence, 1u);
}

// The runtime's one validation names the field and element that failed; the loader's pointer
// is that field's path.
TEST(FdiConfigTest, RuntimeCheckNamesTheFieldTheLoaderReports) {
  const FdiConfig c = LoadFdiConfig(kCommitted);
  EXPECT_TRUE(runtime::CheckFdiParameters(c.params).ok());
  runtime::FdiParameters<double> p = c.params;
  p.mmo_thresholds[2].gamma_b = 0;
  runtime::FdiParamCheck r = runtime::CheckFdiParameters(p);
  EXPECT_EQ(r.field, runtime::FdiParam::kGammaB);
  EXPECT_EQ(r.i, 2);
  EXPECT_EQ(r.problem, runtime::FdiParamProblem::kBelowMin);
  EXPECT_STREQ(runtime::FdiParamFieldOf(r.field).path, "/mmo/thresholds_cm/#/b");
  p = c.params;
  p.mmo_observer[2] = p.mmo_observer[0];
  r = runtime::CheckFdiParameters(p);
  EXPECT_EQ(r.field, runtime::FdiParam::kMmoObserver);
  EXPECT_EQ(r.problem, runtime::FdiParamProblem::kRepeated);
  EXPECT_EQ(r.i, 2);
  EXPECT_EQ(r.other, 0);
  p = c.params;
  p.mmo_rewind_samples = 61;
  EXPECT_TRUE(runtime::CheckFdiParameters(p).ok());
  r = runtime::CheckFdiParameters(p, 60);  // an FdiSystem with MaxRewind 60
  EXPECT_EQ(r.field, runtime::FdiParam::kRewind);
  EXPECT_EQ(r.problem, runtime::FdiParamProblem::kAboveMax);
}

TEST(FdiConfigTest, LimitsAreInclusive) {
  ordered_json j = CommittedJson();
  j["mmo"]["rewind_samples"] = kFdiMaxRewindSamples;
  j["live_zero"]["threshold_ma"] = 4.0;
  const FdiConfig c = ParseFdiConfig(j.dump(), "limits.json");
  EXPECT_EQ(c.params.mmo_rewind_samples, 600u);
  EXPECT_EQ(c.params.live_zero.live_zero_ma, 4.0);
}

TEST(FdiConfigTest, SyntaxErrorAndMissingFile) {
  try {
    ParseFdiConfig("{\"schema\": ", "broken.json");
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().rfind("broken.json", 0), 0u) << e.what();
  }
  try {
    LoadFdiConfig("no/such/fdi.json");
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no/such/fdi.json"), std::string::npos) << e.what();
  }
}

TEST(FdiConfigTest, ObserverNamesAndSlots) {
  ASSERT_EQ(FdiObserverNames().size(), runtime::kNumObserverSlots);
  for (std::size_t s = 0; s < runtime::kNumObserverSlots; ++s) {
    EXPECT_EQ(FdiObserverSlot(FdiObserverNames()[s]), static_cast<int>(s));
  }
  EXPECT_EQ(FdiObserverSlot("x23"), runtime::kX23);
  EXPECT_EQ(FdiObserverSlot("x11"), -1);
  EXPECT_EQ(FdiObserverSlot("X12"), -1);
}

// ---- FdiObserverSet.

struct Models {
  std::array<AnfisModel, 6> models;
  std::array<std::string, 6> sources;
};

Models CommittedModels() {
  Models m;
  for (std::size_t s = 0; s < 6; ++s) {
    m.sources[s] = "mem/" + FdiObserverNames()[s] + ".json";
    m.models[s] = LoadModel(std::string(kObservers) + "/" + FdiObserverNames()[s] + ".json");
  }
  return m;
}

// The Error of building the set from the committed models with one of them edited.
Error FromModelsError(std::size_t slot, const std::function<void(AnfisModel*)>& edit,
                      double sample_time_s = 1.0) {
  Models m = CommittedModels();
  edit(&m.models[slot]);
  try {
    FdiObserverSet::FromModels(std::move(m.models), m.sources, sample_time_s, -10, 70);
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "accepted";
  return Error("", "");
}

int InputIndex(const AnfisModel& m, const std::string& signal, int lag) {
  for (std::size_t i = 0; i < m.num_inputs(); ++i) {
    if (m.inputs()[i].signal == signal && m.inputs()[i].lag == lag) return static_cast<int>(i);
  }
  ADD_FAILURE() << "no input " << signal << "[k-" << lag << "]";
  return 0;
}

TEST(FdiObserverSetTest, CommittedObserversFitTheirSlots) {
  const FdiConfig config = LoadFdiConfig(kCommitted);
  FdiObserverSet set = FdiObserverSet::Load(kObservers, config.sample_time_s, config.band_min_cm,
                                            config.band_max_cm);
  const char* const levels[3] = {"h1_cm", "h2_cm", "h3_cm"};
  for (std::size_t s = 0; s < 6; ++s) {
    SCOPED_TRACE(FdiObserverNames()[s]);
    EXPECT_EQ(set.source(s), std::string(kObservers) + "/" + FdiObserverNames()[s] + ".json");
    EXPECT_EQ(set.model(s).output(), levels[runtime::ObserverSlotState(s)]);
    const runtime::ObserverTable<double>& t = set.table(s);
    EXPECT_EQ(t.band_min, -10.0);
    EXPECT_EQ(t.band_max, 70.0);
    ASSERT_EQ(set.regressors(s).size(), set.model(s).num_inputs());
    EXPECT_EQ(t.regressors, set.regressors(s).data());
    for (std::size_t i = 0; i < set.model(s).num_inputs(); ++i) {
      const ModelInput& in = set.model(s).inputs()[i];
      EXPECT_STREQ(ObserverSignalName(set.regressors(s)[i].signal), in.signal.c_str());
      EXPECT_EQ(set.regressors(s)[i].lag, static_cast<std::uint32_t>(in.lag));
    }
  }
  const runtime::FdiTables<double> tables = set.Tables(config);
  for (std::size_t s = 0; s < 6; ++s) EXPECT_EQ(tables.observers[s], &set.table(s));
  EXPECT_EQ(tables.params.actuator.eta_a_threshold, config.params.actuator.eta_a_threshold);

  // The tables point into the set's heap storage, so they survive a move of the set.
  const FdiObserverSet moved = std::move(set);
  EXPECT_EQ(&moved.table(0), tables.observers[0]);
}

TEST(FdiObserverSetTest, SignalNames) {
  runtime::ObserverSignal s;
  ASSERT_TRUE(ObserverSignalOf("u2_pct", &s));
  EXPECT_EQ(s, runtime::ObserverSignal::kU2);
  ASSERT_TRUE(ObserverSignalOf("self", &s));
  EXPECT_EQ(s, runtime::ObserverSignal::kSelf);
  EXPECT_FALSE(ObserverSignalOf("h4_cm", &s));
  EXPECT_STREQ(ObserverSignalName(runtime::ObserverSignal::kH3), "h3_cm");
}

TEST(FdiObserverSetTest, MissingModelFileNamesThePath) {
  const fs::path dir =
      fs::temp_directory_path() / ("anfis_fdi_observers_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const std::string& name : FdiObserverNames()) {
    if (name != "x23") {
      fs::copy_file(std::string(kObservers) + "/" + name + ".json", dir / (name + ".json"),
                    fs::copy_options::overwrite_existing);
    }
  }
  try {
    FdiObserverSet::Load(dir.string(), 1.0, -10, 70);
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "x23.json").string()), std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

TEST(FdiObserverSetTest, StaticModelIsRefused) {
  const Error e = FromModelsError(runtime::kX31, [](AnfisModel* m) {
    m->set_kind(ModelKind::kStatic);
    m->set_sample_time_s(0);
    for (std::size_t i = 0; i < m->num_inputs(); ++i) {
      m->mutable_input(i).signal.clear();
      m->mutable_input(i).lag = 0;
    }
  });
  EXPECT_EQ(e.where(), "mem/x31.json: /kind") << e.what();
  EXPECT_NE(e.what_only().find("observer"), std::string::npos) << e.what();
}

TEST(FdiObserverSetTest, WrongOutputLevelIsRefused) {
  const Error e = FromModelsError(runtime::kX23, [](AnfisModel* m) { m->set_output("h3_cm"); });
  EXPECT_EQ(e.where(), "mem/x23.json: /output") << e.what();
  EXPECT_NE(e.what_only().find("h2_cm"), std::string::npos) << e.what();
}

TEST(FdiObserverSetTest, LevelOfAnotherSensorIsRefused) {
  // x12 estimates h1 from h2: reading h3 (or h1 itself) would mix the residuals of eq. (17).
  int index = 0;
  const Error e = FromModelsError(runtime::kX12, [&index](AnfisModel* m) {
    index = InputIndex(*m, "h2_cm", 1);
    m->mutable_input(static_cast<std::size_t>(index)).signal = "h3_cm";
  });
  EXPECT_EQ(e.where(), "mem/x12.json: /inputs/" + std::to_string(index) + "/signal") << e.what();
  EXPECT_NE(e.what_only().find("h2_cm only"), std::string::npos) << e.what();
}

TEST(FdiObserverSetTest, InputWithLagZeroIsRefused) {
  int index = 0;
  const Error e = FromModelsError(runtime::kX32, [&index](AnfisModel* m) {
    index = InputIndex(*m, "u2_pct", 1);
    m->mutable_input(static_cast<std::size_t>(index)).lag = 0;
  });
  EXPECT_EQ(e.where(), "mem/x32.json: /inputs/" + std::to_string(index) + "/lag") << e.what();
  EXPECT_NE(e.what_only().find("not causal"), std::string::npos) << e.what();
}

TEST(FdiObserverSetTest, UnknownSignalIsRefused) {
  const Error e = FromModelsError(runtime::kX13, [](AnfisModel* m) {
    m->mutable_input(static_cast<std::size_t>(InputIndex(*m, "h3_cm", 1))).signal = "q_cm3_s";
  });
  EXPECT_NE(e.where().find("mem/x13.json: /inputs/"), std::string::npos) << e.what();
  EXPECT_NE(e.what_only().find("q_cm3_s"), std::string::npos) << e.what();
}

TEST(FdiObserverSetTest, SampleTimeMismatchIsRefused) {
  const Error e = FromModelsError(
      runtime::kX21, [](AnfisModel*) {}, 0.5);
  EXPECT_EQ(e.where(), "mem/x12.json: /sample_time_s") << e.what();  // the first slot fails
  const Error f = FromModelsError(
      runtime::kX21, [](AnfisModel* m) { m->set_sample_time_s(2.0); }, 1.0);
  EXPECT_EQ(f.where(), "mem/x21.json: /sample_time_s") << f.what();
}

}  // namespace
}  // namespace anfis
