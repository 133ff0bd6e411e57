// Observer specs, series-parallel data and free-run evaluation (core/model/observer_data.h,
// core/model/observer_eval.h). The models are one-rule Sugeno systems, i.e. linear filters whose
// recursion has a closed form, so free runs are checked against independent formulas.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "anfis/core/log/log.h"
#include "anfis/core/model/anfis_model.h"
#include "anfis/core/model/observer_data.h"
#include "anfis/core/model/observer_eval.h"
#include "anfis/core/util/error.h"

namespace anfis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A log of n rows at 1 s with the rig columns filled by f(column, row).
template <typename F>
Log MakeLog(size_t n, F f, const std::vector<std::string>& extra = {}) {
  Log log;
  log.columns = RigLogColumns();
  for (const std::string& e : extra) log.columns.push_back(e);
  log.values.assign(log.columns.size(), std::vector<double>(n));
  for (size_t r = 0; r < n; ++r) {
    log.values[0][r] = static_cast<double>(r);
    for (size_t c = 1; c < log.columns.size(); ++c) {
      log.values[c][r] = f(static_cast<double>(c), static_cast<double>(r));
    }
  }
  return log;
}

// Columns t_s,u1,u2,h1,h2,h3 (c = 1..5) hold 10 c + row + offset: every cell is distinct.
Log CountingLog(size_t n, double offset = 0.0) {
  return MakeLog(n, [&](double c, double r) { return 10.0 * c + r + offset; });
}

// A one-rule observer: with a single rule wbar = 1, so y = sum_i p_i z_i + q exactly (eq. (15)),
// a linear filter in the inputs.
AnfisModel LinearObserver(const std::string& output, const std::vector<ModelInput>& inputs,
                          const std::vector<double>& p, double q) {
  AnfisModel m = AnfisModel::Scatter(inputs, 1);
  m.set_name("lin");
  m.set_kind(ModelKind::kObserver);
  m.set_output(output);
  m.set_sample_time_s(1.0);
  m.set_consequent(0, p, q);
  return m;
}

ObserverSpecSet SpecFrom(const std::string& observers_json, const std::string& extra = "") {
  return ParseObserverSpec(
      "{\"schema\": \"anfis.observers/1\", " + extra + "\"observers\": " + observers_json + "}",
      "spec.json");
}

std::string SpecErrorWhere(const std::string& observers_json, std::string* what = nullptr) {
  try {
    SpecFrom(observers_json);
  } catch (const Error& e) {
    if (what) *what = e.what_only();
    return e.where();
  }
  return "";
}

// --- Specs.

// models/predictors.json (docs/fdi.md, "What the observers get wrong as one-step predictors"):
// x12 and x13 with the regressors anfis search chose for the default observers, u1 (and only u1)
// outside the premises, trained series-parallel only.
TEST(ObserverSpec, ThePredictorSpecFollowsTheChosenStructures) {
  const ObserverSpecSet predictors = LoadObserverSpec("models/predictors.json");
  const ObserverSpecSet chosen = LoadObserverSpec("models/observers/spec.json");
  ASSERT_EQ(predictors.observers.size(), 2u);
  for (const ObserverSpec& p : predictors.observers) {
    SCOPED_TRACE(p.name);
    const int c = chosen.IndexOf(p.name);
    ASSERT_GE(c, 0);
    const ObserverSpec& o = chosen.observers[static_cast<size_t>(c)];
    EXPECT_EQ(p.output, "h1_cm");
    ASSERT_EQ(p.regressors.size(), o.regressors.size());
    for (size_t i = 0; i < p.regressors.size(); ++i) {
      EXPECT_EQ(p.regressors[i].signal, o.regressors[i].signal);
      EXPECT_EQ(p.regressors[i].lag, o.regressors[i].lag);
      EXPECT_EQ(p.regressors[i].premise, p.regressors[i].signal != "u1_pct");
    }
    EXPECT_EQ(p.training.value("output_error", true), false);
    EXPECT_EQ(p.training.value("radius", 0.0), o.training.value("radius", -1.0));
  }
}

TEST(ObserverSpec, DefaultSpecHasTheSixObserversOnTheirOwnSensor) {
  const ObserverSpecSet set = LoadObserverSpec("models/observers.json");
  ASSERT_EQ(set.observers.size(), 6u);
  const char* expected[6][3] = {{"x12", "h1_cm", "h2_cm"}, {"x13", "h1_cm", "h3_cm"},
                                {"x21", "h2_cm", "h1_cm"}, {"x23", "h2_cm", "h3_cm"},
                                {"x31", "h3_cm", "h1_cm"}, {"x32", "h3_cm", "h2_cm"}};
  for (size_t i = 0; i < 6; ++i) {
    const ObserverSpec& o = set.observers[i];
    EXPECT_EQ(o.name, expected[i][0]);
    EXPECT_EQ(o.output, expected[i][1]);
    bool has_self = false, has_sensor = false, has_u1 = false, has_u2 = false;
    for (const ObserverRegressor& r : o.regressors) {
      // Only its own sensor j, the two commands and its own estimate (section V).
      EXPECT_TRUE(r.signal == "self" || r.signal == expected[i][2] || r.signal == "u1_pct" ||
                  r.signal == "u2_pct")
          << o.name << " reads " << r.signal;
      has_self |= r.signal == "self";
      has_sensor |= r.signal == expected[i][2];
      has_u1 |= r.signal == "u1_pct";
      has_u2 |= r.signal == "u2_pct";
      // Zero-order hold: u[k] acts only after t_k, so it cannot explain h[k].
      if (r.signal == "u1_pct" || r.signal == "u2_pct") {
        EXPECT_GE(r.lag, 1) << o.name;
      }
    }
    EXPECT_TRUE(has_self && has_sensor && has_u1 && has_u2) << o.name;
    EXPECT_TRUE(o.training.is_object());
  }
  // Every default log can feed every default observer.
  for (const char* log :
       {"data/openloop-train-seed1.csv", "data/openloop-validation-seed101.csv"}) {
    EXPECT_NO_THROW(CheckSpecAgainstLog(set, ReadLogCsv(log), log, true)) << log;
  }
}

TEST(ObserverSpec, NamesModelInputsAndMergesTraining) {
  const ObserverSpecSet set = SpecFrom(
      R"([{"name": "x23", "output": "h2_cm",
           "regressors": [{"signal": "self", "lag": 1}, {"signal": "h3_cm", "lag": 0},
                          {"signal": "u1_pct", "lag": 3}],
           "training": {"mfs": 4, "nested": {"b": 2}}}])",
      R"("training": {"mfs": 2, "epochs": 10, "nested": {"a": 1}}, )");
  const ObserverSpec& o = set.observers.at(0);
  EXPECT_EQ(o.MaxLag(), 3);
  const std::vector<ModelInput> in = o.ModelInputs();
  ASSERT_EQ(in.size(), 3u);
  EXPECT_EQ(in[0].name, "self[k-1]");
  EXPECT_EQ(in[1].name, "h3_cm[k]");
  EXPECT_EQ(in[2].name, "u1_pct[k-3]");
  EXPECT_EQ(in[2].signal, "u1_pct");
  EXPECT_EQ(in[2].lag, 3);
  EXPECT_EQ(o.training,
            nlohmann::json::parse(R"({"mfs": 4, "epochs": 10, "nested": {"a": 1, "b": 2}})"));
  EXPECT_EQ(set.IndexOf("x23"), 0);
  EXPECT_EQ(set.IndexOf("x99"), -1);
  EXPECT_EQ(TrueLevelColumn("h2_cm"), "h2_true_cm");
  EXPECT_EQ(TrueLevelColumn("level"), "level_true");
}

TEST(ObserverSpec, ErrorsNameTheJsonPath) {
  const std::string ok_reg = R"({"signal": "h3_cm", "lag": 1})";
  auto obs = [](const std::string& regs, const std::string& extra = "") {
    return R"([{"name": "x23", "output": "h2_cm", "regressors": [)" + regs + "]" + extra + "}]";
  };
  std::string what;
  EXPECT_EQ(SpecErrorWhere(obs(R"({"signal": "self", "lag": 0})"), &what),
            "spec.json: /observers/0/regressors/0/lag");
  EXPECT_NE(what.find("lag >= 1"), std::string::npos) << what;
  EXPECT_EQ(SpecErrorWhere(obs(ok_reg + R"(, {"signal": "u1_pct", "lag": -1})"), &what),
            "spec.json: /observers/0/regressors/1/lag");
  EXPECT_EQ(SpecErrorWhere(obs(ok_reg + ", " + ok_reg), &what),
            "spec.json: /observers/0/regressors/1");
  EXPECT_NE(what.find("h3_cm[k-1]"), std::string::npos) << what;
  EXPECT_EQ(SpecErrorWhere(obs(R"({"signal": "h3_cm", "lag": 1, "lagg": 2})"), &what),
            "spec.json: /observers/0/regressors/0/lagg");
  EXPECT_NE(what.find("unknown field"), std::string::npos) << what;
  EXPECT_EQ(SpecErrorWhere(obs(R"({"signal": "h3_cm", "lag": 1, "premise": false})"), &what),
            "spec.json: /observers/0/regressors");
  EXPECT_NE(what.find("at least one"), std::string::npos) << what;
  EXPECT_EQ(SpecErrorWhere(obs(R"({"signal": "h3_cm", "lag": 1, "premise": 0})"), &what),
            "spec.json: /observers/0/regressors/0/premise");
  {
    const ObserverSpecSet set =
        SpecFrom(obs(ok_reg + R"(, {"signal": "u1_pct", "lag": 1, "premise": false})"));
    ASSERT_EQ(set.observers[0].regressors.size(), 2u);
    EXPECT_TRUE(set.observers[0].regressors[0].premise);
    EXPECT_FALSE(set.observers[0].regressors[1].premise);
    EXPECT_FALSE(set.observers[0].ModelInputs()[1].premise);
  }
  EXPECT_EQ(SpecErrorWhere(obs(ok_reg, R"(, "mfs": 3)"), &what), "spec.json: /observers/0/mfs");
  EXPECT_EQ(SpecErrorWhere(obs(R"({"signal": "h2_cm", "lag": 1})"), &what),
            "spec.json: /observers/0/regressors/0/signal");
  EXPECT_NE(what.find("self"), std::string::npos) << what;
  EXPECT_EQ(SpecErrorWhere(obs(R"({"signal": "h3_true_cm", "lag": 1})"), &what),
            "spec.json: /observers/0/regressors/0/signal");
  EXPECT_EQ(SpecErrorWhere(obs(""), &what), "spec.json: /observers/0/regressors");
  EXPECT_EQ(SpecErrorWhere(obs(ok_reg, R"(, "training": 3)"), &what),
            "spec.json: /observers/0/training");
  EXPECT_EQ(SpecErrorWhere("[" + obs(ok_reg).substr(1, obs(ok_reg).size() - 2) + ", " +
                               obs(ok_reg).substr(1, obs(ok_reg).size() - 2) + "]",
                           &what),
            "spec.json: /observers/1/name");
  EXPECT_EQ(SpecErrorWhere("[]", &what), "spec.json: /observers");
  try {
    ParseObserverSpec(
        R"({"schema": "anfis.observers/1", "search": [1], "observers": )" + obs(ok_reg) + "}",
        "s.json");
    FAIL() << "a search that is not an object was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "s.json: /search");
  }
  // The default spec carries the search object for anfis search, verbatim.
  const ObserverSpecSet defaults = LoadObserverSpec("models/observers.json");
  EXPECT_TRUE(defaults.search.contains("radius"));
  EXPECT_TRUE(defaults.search.contains("sensor_lags"));
  try {
    ParseObserverSpec(R"({"schema": "anfis.observers/2", "observers": []})", "s.json");
    FAIL() << "wrong schema accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "s.json: /schema");
  }
}

TEST(ObserverSpec, UnknownSignalFailsAgainstTheLogBeforeAnyTraining) {
  const ObserverSpecSet set = SpecFrom(
      R"([{"name": "x23", "output": "h2_cm",
           "regressors": [{"signal": "self", "lag": 1}, {"signal": "h4_cm", "lag": 1}]}])");
  const Log log = CountingLog(5);
  try {
    CheckSpecAgainstLog(set, log, "data/a.csv");
    FAIL() << "unknown signal accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "spec.json: /observers/0/regressors/1/signal");
    EXPECT_NE(e.what_only().find("\"h4_cm\""), std::string::npos) << e.what();
    EXPECT_NE(e.what_only().find("data/a.csv"), std::string::npos) << e.what();
  }
  const ObserverSpecSet out = SpecFrom(
      R"([{"name": "x", "output": "h9_cm", "regressors": [{"signal": "self", "lag": 1}]}])");
  try {
    CheckSpecAgainstLog(out, log, "data/a.csv");
    FAIL() << "unknown output accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "spec.json: /observers/0/output");
  }
  // The true level is only required when asked for.
  const ObserverSpecSet good = SpecFrom(
      R"([{"name": "x", "output": "h2_cm", "regressors": [{"signal": "self", "lag": 1}]}])");
  EXPECT_NO_THROW(CheckSpecAgainstLog(good, log, "data/a.csv"));
  EXPECT_THROW(CheckSpecAgainstLog(good, log, "data/a.csv", true), Error);
}

// --- Series-parallel data.

TEST(SeriesParallelData, RowsAndLagsByHand) {
  // Regressors self[k-1], h3[k], h3[k-2], u1[k-1]: largest lag 2, rows k = 2 ... 5.
  // Cells: u1 = 10 + k, u2 = 20 + k, h1 = 30 + k, h2 = 40 + k, h3 = 50 + k.
  const std::vector<ObserverRegressor> regs = {
      {"self", 1}, {"h3_cm", 0}, {"h3_cm", 2}, {"u1_pct", 1}};
  const SeriesParallelData sp = MakeSeriesParallelData("h2_cm", regs, {{"a.csv", CountingLog(6)}});
  const RegressionData& d = sp.data;
  EXPECT_EQ(d.input_names,
            (std::vector<std::string>{"self[k-1]", "h3_cm[k]", "h3_cm[k-2]", "u1_pct[k-1]"}));
  EXPECT_EQ(d.target_name, "h2_cm");
  ASSERT_EQ(d.num_rows, 4u);
  ASSERT_EQ(d.num_inputs, 4u);
  const std::vector<double> x = {41, 52, 50, 11,   // k = 2: h2[1], h3[2], h3[0], u1[1]
                                 42, 53, 51, 12,   // k = 3
                                 43, 54, 52, 13,   // k = 4
                                 44, 55, 53, 14};  // k = 5
  EXPECT_EQ(d.x, x);
  EXPECT_EQ(d.y, (std::vector<double>{42, 43, 44, 45}));
  ASSERT_EQ(sp.segments.size(), 1u);
  EXPECT_EQ(sp.segments[0].first_log_row, 2u);
  EXPECT_EQ(sp.segments[0].num_rows, 4u);
  EXPECT_EQ(sp.sample_time_s, 1.0);
}

TEST(SeriesParallelData, LagsNeverCrossALogBoundary) {
  const std::vector<ObserverRegressor> regs = {{"self", 1}, {"h1_cm", 3}, {"u2_pct", 2}};
  // Log b's cells are 1000 above log a's: a row mixing the two would show both ranges.
  const SeriesParallelData sp = MakeSeriesParallelData(
      "h3_cm", regs, {{"a.csv", CountingLog(7)}, {"b.csv", CountingLog(5, 1000.0)}});
  const RegressionData& d = sp.data;
  ASSERT_EQ(d.num_rows, 4u + 2u);
  ASSERT_EQ(sp.segments.size(), 2u);
  EXPECT_EQ(sp.segments[1].source, "b.csv");
  EXPECT_EQ(sp.segments[1].first_data_row, 4u);
  EXPECT_EQ(sp.segments[1].first_log_row, 3u);
  for (size_t r = 0; r < d.num_rows; ++r) {
    const bool in_b = r >= 4;
    for (size_t i = 0; i < d.num_inputs; ++i) EXPECT_EQ(d.X(r, i) >= 1000.0, in_b) << r;
    EXPECT_EQ(d.y[r] >= 1000.0, in_b) << r;
  }
  // First row of b: k = 3 of b: h3[2], h1[0], u2[1], target h3[3].
  EXPECT_EQ(d.X(4, 0), 1052.0);
  EXPECT_EQ(d.X(4, 1), 1030.0);
  EXPECT_EQ(d.X(4, 2), 1021.0);
  EXPECT_EQ(d.y[4], 1053.0);
}

TEST(SeriesParallelData, TrueLevelOptions) {
  Log log = MakeLog(4, [](double c, double r) { return 10.0 * c + r; }, {"h2_true_cm"});
  for (size_t r = 0; r < 4; ++r)
    log.MutableColumn("h2_true_cm")[r] = 100.0 + static_cast<double>(r);
  SeriesParallelOptions o;
  o.self_from_true_level = true;
  SeriesParallelData sp = MakeSeriesParallelData("h2_cm", {{"self", 1}}, {{"a.csv", log}}, o);
  EXPECT_EQ(sp.data.x, (std::vector<double>{100, 101, 102}));
  EXPECT_EQ(sp.data.y, (std::vector<double>{41, 42, 43}));
  o.target_from_true_level = true;
  sp = MakeSeriesParallelData("h2_cm", {{"self", 1}}, {{"a.csv", log}}, o);
  EXPECT_EQ(sp.data.y, (std::vector<double>{101, 102, 103}));
  EXPECT_EQ(sp.data.target_name, "h2_true_cm");
  // A log without the true level: a clear error naming the log and the column.
  try {
    MakeSeriesParallelData("h2_cm", {{"self", 1}}, {{"rig.csv", CountingLog(4)}}, o);
    FAIL() << "missing true level accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "rig.csv");
    EXPECT_NE(e.what_only().find("\"h2_true_cm\""), std::string::npos) << e.what();
  }
}

TEST(SeriesParallelData, BadInputNamesTheLogAndColumn) {
  const std::vector<ObserverRegressor> regs = {{"self", 1}, {"h3_cm", 2}};
  Log no_h3 = CountingLog(6);
  no_h3.values.erase(no_h3.values.begin() + 5);
  no_h3.columns.erase(no_h3.columns.begin() + 5);
  try {
    MakeSeriesParallelData("h2_cm", regs, {{"a.csv", CountingLog(6)}, {"b.csv", no_h3}});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "b.csv");
    EXPECT_NE(e.what_only().find("missing column \"h3_cm\""), std::string::npos) << e.what();
  }
  try {
    MakeSeriesParallelData("h2_cm", regs, {{"short.csv", CountingLog(2)}});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "short.csv");
    EXPECT_NE(e.what_only().find("at least 3"), std::string::npos) << e.what();
  }
  Log nan = CountingLog(6);
  nan.MutableColumn("h3_cm")[3] = kNaN;
  try {
    MakeSeriesParallelData("h2_cm", regs, {{"nan.csv", nan}});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "nan.csv");
    EXPECT_NE(e.what_only().find("row 4 (t = 3 s) of column \"h3_cm\""), std::string::npos)
        << e.what();
  }
  Log slow = CountingLog(6);
  for (double& t : slow.MutableColumn("t_s")) t *= 2.0;
  EXPECT_THROW(MakeSeriesParallelData("h2_cm", regs, {{"a.csv", CountingLog(6)}, {"s.csv", slow}}),
               Error);
  EXPECT_THROW(MakeSeriesParallelData("h2_cm", regs, {}), Error);
  EXPECT_THROW(MakeSeriesParallelData("h2_cm", {{"self", 0}}, {{"a.csv", CountingLog(6)}}), Error);
}

TEST(SeriesParallelData, DefaultObserverOnTheDefaultLogs) {
  const ObserverSpecSet set = LoadObserverSpec("models/observers.json");
  const ObserverSpec& x23 = set.observers.at(static_cast<size_t>(set.IndexOf("x23")));
  const std::vector<SourcedLog> logs =
      ReadLogs({"data/openloop-train-seed1.csv", "data/openloop-train-seed2.csv"});
  const SeriesParallelData sp = MakeSeriesParallelData(x23, logs);
  const size_t lag = static_cast<size_t>(x23.MaxLag());
  ASSERT_EQ(sp.data.num_rows, logs[0].log.rows() - lag + logs[1].log.rows() - lag);
  ASSERT_EQ(sp.segments.size(), 2u);
  // Spot checks against the log cells, at the start of each log and in the middle of the first.
  for (const auto& [seg, k] : {std::pair<size_t, size_t>{0, lag}, {0, 5000}, {1, lag}}) {
    const Log& log = logs[seg].log;
    const size_t row = sp.segments[seg].first_data_row + (k - sp.segments[seg].first_log_row);
    for (size_t i = 0; i < x23.regressors.size(); ++i) {
      const ObserverRegressor& r = x23.regressors[i];
      const std::string column = r.signal == "self" ? "h2_cm" : r.signal;
      EXPECT_EQ(sp.data.X(row, i), log.Column(column)[k - static_cast<size_t>(r.lag)])
          << RegressorName(r) << " at k = " << k;
    }
    EXPECT_EQ(sp.data.y[row], log.Column("h2_cm")[k]);
  }
}

// --- Free-run evaluation.

TEST(ObserverEval, FreeRunOfAFirstOrderFilterMatchesItsClosedForm) {
  // x[k] = a x[k-1] + b u1[k-1] + c with a = 0.9, b = 0.2, c = 1, u1 = 20 %: the fixed point is
  // xs = (b u + c) / (1 - a) = 50 cm and x[k] = xs + (x[0] - xs) a^k. The self input is scaled
  // (offset 10, scale 5), so the consequent is p0 = 5 a on z0 = (x - 10) / 5 and q = c + 10 a.
  const size_t n = 300;
  Log log = MakeLog(n, [](double c, double r) {
    if (c == 1) return 20.0;                                     // u1
    if (c == 4) return r == 0 ? 5.0 : 30.0 + std::sin(0.1 * r);  // h2: only h2[0] feeds the run
    return 1.0;
  });
  AnfisModel m = LinearObserver("h2_cm", {{"self[k-1]", "self", 1}, {"u1_pct[k-1]", "u1_pct", 1}},
                                {4.5, 0.2}, 1.0 + 9.0);
  m.set_scaling(0, 10.0, 5.0);
  const ObserverEvalResult r = EvaluateObserver(m, log, "f.csv");
  ASSERT_FALSE(r.diverged);
  EXPECT_EQ(r.first_row, 1u);
  EXPECT_EQ(r.num_evaluated, n - 1);
  EXPECT_EQ(r.free_run[0], 5.0);
  const std::vector<double>& h2 = log.Column("h2_cm");
  double sum_sq_free = 0.0, sum_sq_one = 0.0;
  for (size_t k = 1; k < n; ++k) {
    const double closed = 50.0 + (5.0 - 50.0) * std::pow(0.9, static_cast<double>(k));
    EXPECT_NEAR(r.free_run[k], closed, 1e-11) << k;
    const double one = 0.9 * h2[k - 1] + 0.2 * 20.0 + 1.0;
    EXPECT_NEAR(r.one_step[k], one, 1e-11) << k;
    sum_sq_free += (closed - h2[k]) * (closed - h2[k]);
    sum_sq_one += (one - h2[k]) * (one - h2[k]);
  }
  EXPECT_NEAR(r.free_run_rmse, std::sqrt(sum_sq_free / static_cast<double>(n - 1)), 1e-10);
  EXPECT_NEAR(r.one_step_rmse, std::sqrt(sum_sq_one / static_cast<double>(n - 1)), 1e-10);
}

TEST(ObserverEval, InitialisesFromTheLevelOverTheFirstMaxLagSamples) {
  // x[k] = 0.5 x[k-2]: rows 0 and 1 come from the measured level, then each parity halves.
  Log log = MakeLog(12, [](double c, double r) { return c == 5 ? 40.0 + r : 0.0; });
  const AnfisModel m = LinearObserver("h3_cm", {{"s2", "self", 2}}, {0.5}, 0.0);
  const ObserverEvalResult r = EvaluateObserver(m, log, "f.csv");
  EXPECT_EQ(r.first_row, 2u);
  for (size_t k = 0; k < 12; ++k) {
    const double start = 40.0 + static_cast<double>(k % 2);
    EXPECT_DOUBLE_EQ(r.free_run[k], start * std::pow(0.5, static_cast<double>(k / 2))) << k;
  }
}

TEST(ObserverEval, OneStepAndFreeRunErrorsOfAModelWithAKnownBias) {
  // Level ramp h2[k] = 0.5 k; the model x[k] = x[k-1] + 0.4 falls behind by 0.1 cm per step:
  // one-step error -0.1 everywhere, free-run error -0.1 k.
  const size_t n = 101;
  Log log = MakeLog(n, [](double c, double r) { return c == 4 ? 0.5 * r : 0.0; }, {"h2_true_cm"});
  for (size_t k = 0; k < n; ++k)
    log.MutableColumn("h2_true_cm")[k] = 0.5 * static_cast<double>(k) + 0.05;
  const AnfisModel m = LinearObserver("h2_cm", {{"self[k-1]", "self", 1}}, {1.0}, 0.4);
  const ObserverEvalResult r = EvaluateObserver(m, log, "ramp.csv");
  ASSERT_FALSE(r.diverged);
  EXPECT_NEAR(r.one_step_rmse, 0.1, 1e-12);
  EXPECT_NEAR(r.one_step_max_abs_error, 0.1, 1e-12);
  const double m_count =
      static_cast<double>(n - 1);  // k = 1 ... 100: sum k^2 = m (m + 1) (2 m + 1) / 6
  const double sum_k2 = m_count * (m_count + 1) * (2 * m_count + 1) / 6.0;
  EXPECT_NEAR(r.free_run_rmse, 0.1 * std::sqrt(sum_k2 / m_count), 1e-9);
  EXPECT_NEAR(r.free_run_max_abs_error, 10.0, 1e-9);
  EXPECT_EQ(r.free_run_rmse_before_divergence, r.free_run_rmse);
  // Against the true level (0.05 cm above the measured one) the one-step error is -0.15.
  ObserverEvalOptions o;
  o.reference = LevelSource::kTrueLevel;
  const ObserverEvalResult t = EvaluateObserver(m, log, "ramp.csv", o);
  EXPECT_EQ(t.reference_column, "h2_true_cm");
  EXPECT_NEAR(t.one_step_rmse, 0.15, 1e-12);
  // Initialised from the true level instead: the free run starts at 0.05 cm.
  o.initial_level = LevelSource::kTrueLevel;
  const ObserverEvalResult u = EvaluateObserver(m, log, "ramp.csv", o);
  EXPECT_NEAR(u.free_run[n - 1], 0.05 + 0.4 * m_count, 1e-9);
  EXPECT_NE(r.BriefReport().find("no divergence"), std::string::npos) << r.BriefReport();
}

TEST(ObserverEval, DivergenceIsFlaggedWithTheSampleIndex) {
  // x[k] = 1.1 x[k-1] from 10 cm leaves the band [-10, 70] cm at the first k with 10 1.1^k > 70.
  Log log = MakeLog(100, [](double c, double) { return c == 4 ? 10.0 : 0.0; });
  const AnfisModel m = LinearObserver("h2_cm", {{"self[k-1]", "self", 1}}, {1.1}, 0.0);
  size_t expected = 0;
  for (double x = 10.0; x <= 70.0; x *= 1.1) ++expected;
  const ObserverEvalResult r = EvaluateObserver(m, log, "up.csv");
  ASSERT_TRUE(r.diverged);
  EXPECT_EQ(r.divergence_row, expected);
  EXPECT_EQ(r.divergence_time_s, static_cast<double>(expected));
  EXPECT_TRUE(std::isinf(r.free_run_rmse));
  EXPECT_TRUE(std::isinf(r.free_run_max_abs_error));
  EXPECT_EQ(r.free_run_samples_before_divergence, expected - 1);
  EXPECT_TRUE(std::isfinite(r.free_run[expected - 1]));
  EXPECT_TRUE(std::isnan(r.free_run[expected]));
  EXPECT_TRUE(std::isnan(r.free_run[99]));
  EXPECT_NE(r.divergence_reason.find("outside [-10, 70] cm"), std::string::npos)
      << r.divergence_reason;
  EXPECT_NE(r.BriefReport().find("DIVERGED at row " + std::to_string(expected)), std::string::npos);
  // The one-step form of the same model is fine: it always restarts from the log.
  EXPECT_NEAR(r.one_step_rmse, 1.0, 1e-12);

  // A non-finite estimate (overflow) is a divergence too, never a crash.
  const AnfisModel huge = LinearObserver("h2_cm", {{"self[k-1]", "self", 1}}, {1e300}, 0.0);
  ObserverEvalOptions wide;
  wide.band_min_cm = -1e308;
  wide.band_max_cm = 1e308;
  const ObserverEvalResult h = EvaluateObserver(huge, log, "up.csv", wide);
  ASSERT_TRUE(h.diverged);
  EXPECT_EQ(h.divergence_row, 2u);
  EXPECT_NE(h.divergence_reason.find("forward pass failed"), std::string::npos);
}

TEST(ObserverEval, BadInputThrowsBeforeTheRun) {
  Log log = CountingLog(10);
  const AnfisModel m = LinearObserver("h2_cm", {{"h4", "h4_cm", 1}, {"s", "self", 1}}, {1, 0}, 0);
  try {
    EvaluateObserver(m, log, "x.csv");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "x.csv");
    EXPECT_NE(e.what_only().find("\"h4_cm\""), std::string::npos) << e.what();
  }
  const AnfisModel ok = LinearObserver("h2_cm", {{"s", "self", 1}}, {1}, 0);
  ObserverEvalOptions o;
  o.reference = LevelSource::kTrueLevel;
  EXPECT_THROW(EvaluateObserver(ok, log, "x.csv", o), Error);  // no h2_true_cm
  EXPECT_THROW(EvaluateObserver(ok, CountingLog(1), "x.csv"), Error);
  Log nan = CountingLog(10);
  nan.MutableColumn("h2_cm")[0] = kNaN;
  EXPECT_THROW(EvaluateObserver(ok, nan, "x.csv"), Error);
  AnfisModel stat = ok;
  stat.set_kind(ModelKind::kStatic);
  stat.mutable_input(0) = {"s", "", 0};
  stat.set_sample_time_s(0.0);
  EXPECT_THROW(EvaluateObserver(stat, log, "x.csv"), Error);
  o = {};
  o.band_min_cm = 5;
  o.band_max_cm = 5;
  EXPECT_THROW(EvaluateObserver(ok, log, "x.csv", o), Error);
}

TEST(ObserverEval, OneStepEqualsTheStaticModelOnTheSeriesParallelData) {
  // On a real log: the evaluator's one-step estimates and EvaluateStatic on the training data
  // set must be the same numbers (same regressors, same rows).
  const std::vector<SourcedLog> logs = ReadLogs({"data/openloop-validation-seed101.csv"});
  const std::vector<ObserverRegressor> regs = {{"self", 1}, {"h3_cm", 0}, {"u1_pct", 2}};
  AnfisModel m = LinearObserver(
      "h2_cm", {{"self[k-1]", "self", 1}, {"h3_cm[k]", "h3_cm", 0}, {"u1_pct[k-2]", "u1_pct", 2}},
      {0.95, 0.06, 0.002}, 0.0);
  const SeriesParallelData sp = MakeSeriesParallelData("h2_cm", regs, logs);
  const StaticEvalResult s = EvaluateStatic(m, sp.data, "validation");
  const ObserverEvalResult r = EvaluateObserver(m, logs[0].log, logs[0].source);
  ASSERT_EQ(s.prediction.size(), r.num_evaluated);
  for (size_t i = 0; i < s.prediction.size(); ++i) {
    ASSERT_EQ(s.prediction[i], r.one_step[i + r.first_row]) << i;
  }
  EXPECT_DOUBLE_EQ(s.rmse, r.one_step_rmse);
  EXPECT_FALSE(r.diverged);
}

TEST(StaticEval, RmseOfAKnownLinearMap) {
  // y = 2 x0 - x1 + 1 exactly; the data's target is off by +-0.5, so the RMSE is 0.5.
  AnfisModel m = AnfisModel::Scatter({{"a", "", 0}, {"b", "", 0}}, 1);
  m.set_name("lin");
  m.set_output("y");
  m.set_consequent(0, {2.0, -1.0}, 1.0);
  RegressionData d;
  d.num_rows = 4;
  d.num_inputs = 2;
  d.x = {0, 0, 1, 2, 3, 1, -1, 4};
  d.y = {1.5, 0.5, 6.5, -5.5};
  const StaticEvalResult r = EvaluateStatic(m, d, "d");
  EXPECT_EQ(r.prediction, (std::vector<double>{1, 1, 6, -5}));
  EXPECT_NEAR(r.rmse, 0.5, 1e-15);
  EXPECT_NEAR(r.max_abs_error, 0.5, 1e-15);
  d.num_inputs = 1;
  EXPECT_THROW(EvaluateStatic(m, d, "d"), Error);
}

}  // namespace
}  // namespace anfis
