// One-step predictors in the FDI (FdiTables::predictors, runtime/fdi_system.h): the one-step
// forms predict from the FDI's ring of past samples, so giving each slot its own observer table as
// predictor changes nothing; with the committed predictors (models/observers/one-step, trained by
// models/predictors.json) the one-step residual is h1 less the mean of their series-parallel
// predictions, sample for sample; and Init refuses a predictor of another x_ij. Also the host
// side: models/fdi.json names them, FdiObserverSet finds them,
// and a configuration naming a predictor the models folder lacks is refused at its JSON pointer,
// as is a change-time slack with an MMO model reading u1 at a lag above 1.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <string>

#include "anfis/core/fdi/fdi_config.h"
#include "anfis/core/fdi/fdi_observers.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/random.h"
#include "anfis/runtime/dedicated_observer.h"
#include "anfis/runtime/fdi_system.h"

namespace anfis {
namespace {

using runtime::FdiInitStatus;
using runtime::FdiInput;
using runtime::FdiOutput;
using runtime::FdiTables;
using runtime::ObserverSignal;

constexpr char kVariant[] = "models/fdi.json";

struct Variant {
  FdiConfig config = LoadFdiConfig(kVariant);
  FdiObserverSet set = FdiObserverSet::Load("models/observers", config.sample_time_s,
                                            config.band_min_cm, config.band_max_cm);
};
const Variant& TheVariant() {
  static const Variant* const v = new Variant();  // never destroyed: used by every test
  return *v;
}

// A wandering open-loop excitation: levels 10-30 cm with noise, u1 and u2 stepping.
struct Excitation {
  explicit Excitation(std::uint64_t seed) : random(seed) {}
  FdiInput<double> Next() {
    for (double& h : level) h = std::fmin(30.0, std::fmax(10.0, h + 0.05 * random.Normal()));
    if (random.Uniform(0.0, 1.0) < 0.05) u1 = random.Uniform(0.0, 100.0);
    if (random.Uniform(0.0, 1.0) < 0.02) u2 = random.Uniform(0.0, 60.0);
    return FdiInput<double>{{level[0], level[1], level[2]}, u1, u2, 12.0, 20.0};
  }
  Random random;
  double level[3] = {22.0, 19.0, 16.0};
  double u1 = 50.0;
  double u2 = 10.0;
};

constexpr int kSamples = 400;

TEST(FdiPredictorsTest, TheVariantNamesX12AndX13AndTheFolderHoldsThem) {
  const Variant& v = TheVariant();
  ASSERT_EQ(v.config.one_step_predictors, (std::vector<int>{runtime::kX12, runtime::kX13}));
  for (std::size_t s = 0; s < 6; ++s) {
    const bool expected = s == runtime::kX12 || s == runtime::kX13;
    EXPECT_EQ(v.set.has_predictor(s), expected) << FdiObserverNames()[s];
  }
  const FdiTables<double> t = v.set.Tables(v.config);
  EXPECT_EQ(t.predictors[runtime::kX12], &v.set.table(6 + runtime::kX12));
  EXPECT_EQ(t.predictors[runtime::kX13], &v.set.table(6 + runtime::kX13));
  EXPECT_EQ(t.predictors[runtime::kX23], nullptr);
  // The predictors are other models than the observers: u1 outside the premises.
  for (const std::size_t s : {runtime::kX12, runtime::kX13}) {
    bool outside = false;
    for (const ModelInput& in : v.set.model(6 + s).inputs()) outside |= !in.premise;
    EXPECT_TRUE(outside) << FdiObserverNames()[s];
    for (const ModelInput& in : v.set.model(s).inputs()) EXPECT_TRUE(in.premise);
  }
}

TEST(FdiPredictorsTest, TheObserversOwnTablesAsPredictorsChangeNothing) {
  const Variant& v = TheVariant();
  FdiConfig own = v.config;
  own.one_step_predictors.clear();
  const FdiTables<double> plain = v.set.Tables(own);
  FdiTables<double> same = plain;
  for (std::size_t s = 0; s < 6; ++s) same.predictors[s] = plain.observers[s];
  auto a = std::make_unique<HostFdiSystem>();
  auto b = std::make_unique<HostFdiSystem>();
  Excitation ea(7), eb(7);
  const FdiInput<double> first = ea.Next();
  eb.Next();
  ASSERT_EQ(a->Init(plain, first.h_cm, first.u1_seen_pct, first.u2_seen_pct), FdiInitStatus::kOk);
  ASSERT_EQ(b->Init(same, first.h_cm, first.u1_seen_pct, first.u2_seen_pct), FdiInitStatus::kOk);
  for (int k = 0; k < kSamples; ++k) {
    const FdiOutput<double> oa = a->Step(ea.Next());
    const FdiOutput<double> ob = b->Step(eb.Next());
    ASSERT_EQ(oa.one_step_residual_cm, ob.one_step_residual_cm) << "sample " << k;
    ASSERT_EQ(oa.f_act, ob.f_act) << "sample " << k;
    ASSERT_EQ(oa.u1_cmd_pct, ob.u1_cmd_pct) << "sample " << k;
  }
}

// The residual against two DedicatedObservers bound to the predictor tables and fed the samples
// the FDI sees (sample k's u1 and u2 completed with what the valves received until k + 1).
TEST(FdiPredictorsTest, TheResidualIsH1LessTheMeanOfThePredictorsPredictions) {
  const Variant& v = TheVariant();
  const FdiTables<double> t = v.set.Tables(v.config);
  auto fdi = std::make_unique<HostFdiSystem>();
  Excitation e(11);
  const FdiInput<double> first = e.Next();
  ASSERT_EQ(fdi->Init(t, first.h_cm, first.u1_seen_pct, first.u2_seen_pct), FdiInitStatus::kOk);
  HostFdiSystem::Observer p12, p13;
  ASSERT_TRUE(p12.Bind(t.predictors[runtime::kX12]));
  ASSERT_TRUE(p13.Bind(t.predictors[runtime::kX13]));
  const double s0[5] = {first.h_cm[0], first.h_cm[1], first.h_cm[2], first.u1_seen_pct,
                        first.u2_seen_pct};
  p12.Push(s0, s0[0]);
  p13.Push(s0, s0[0]);
  double worst = 0.0;
  int nonzero = 0;
  for (int k = 0; k < kSamples; ++k) {
    const FdiInput<double> in = e.Next();
    const FdiOutput<double> out = fdi->Step(in);
    double y12 = 0.0, y13 = 0.0;
    for (HostFdiSystem::Observer* p : {&p12, &p13}) {
      p->PatchLatest(ObserverSignal::kU1, in.u1_seen_pct);
      p->PatchLatest(ObserverSignal::kU2, in.u2_seen_pct);
      const double s[5] = {in.h_cm[0], in.h_cm[1], in.h_cm[2], 0.0, 0.0};  // u: lag >= 1 only
      p->Push(s, in.h_cm[0]);
    }
    ASSERT_EQ(p12.PredictOneStep(ObserverSignal::kH1, &y12), runtime::ObserverStatus::kOk);
    ASSERT_EQ(p13.PredictOneStep(ObserverSignal::kH1, &y13), runtime::ObserverStatus::kOk);
    const double expected = in.h_cm[0] - 0.5 * (y12 + y13);
    worst = std::fmax(worst, std::fabs(out.one_step_residual_cm - expected));
    if (out.one_step_residual_cm != 0.0) ++nonzero;
  }
  EXPECT_LE(worst, 1e-12);
  EXPECT_EQ(nonzero, kSamples);
}

TEST(FdiPredictorsTest, InitRefusesAPredictorOfAnotherObserver) {
  const Variant& v = TheVariant();
  const Excitation e(3);
  for (const std::size_t other : {runtime::kX13, runtime::kX21}) {
    FdiTables<double> t = v.set.Tables(v.config);
    t.predictors[runtime::kX12] = &v.set.table(other);
    auto fdi = std::make_unique<HostFdiSystem>();
    EXPECT_EQ(fdi->Init(t, e.level, e.u1, e.u2), FdiInitStatus::kBadObserver)
        << FdiObserverNames()[other];
    EXPECT_FALSE(fdi->initialised());
  }
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(FdiPredictorsTest, AConfigurationNamingAMissingPredictorIsRefused) {
  const Variant& v = TheVariant();
  FdiConfig c = v.config;
  c.one_step_predictors.push_back(runtime::kX23);
  const std::string what = ErrorOf([&] { (void)v.set.Tables(c); });
  EXPECT_NE(what.find("/one_step_predictors/2"), std::string::npos) << what;
  EXPECT_NE(what.find("models/observers/one-step/x23.json not found"), std::string::npos) << what;
}

// The change time's slack (mmo.one_step.change_slack_samples) needs every MMO model to read u1
// at lag 1 only: a models folder whose x23 reads u1[k-2] is refused at the setting's JSON
// pointer, naming the observer and the lag; the same folder is accepted without the slack.
TEST(FdiPredictorsTest, ASlackWithAnMmoModelReadingU1AtLagTwoIsRefused) {
  namespace fs = std::filesystem;
  const Variant& v = TheVariant();
  const fs::path dir = fs::temp_directory_path() / "anfis-fdi-slack-lag-test";
  fs::remove_all(dir);
  fs::copy("models/observers", dir, fs::copy_options::recursive);
  std::stringstream text;
  text << std::ifstream(dir / "x23.json").rdbuf();
  std::string json = text.str();
  const std::string from = "\"signal\": \"u1_pct\",\n      \"lag\": 1,";
  const std::size_t at = json.find(from);
  ASSERT_NE(at, std::string::npos);
  json.replace(at, from.size(), "\"signal\": \"u1_pct\",\n      \"lag\": 2,");
  std::ofstream(dir / "x23.json") << json;
  const FdiObserverSet lagged = FdiObserverSet::Load(dir.string(), v.config.sample_time_s,
                                                     v.config.band_min_cm, v.config.band_max_cm);
  FdiConfig c = v.config;
  c.params.one_step_mmo.change_slack_samples = 1;
  const std::string what = ErrorOf([&] { (void)lagged.Tables(c); });
  EXPECT_NE(what.find("/mmo/one_step/change_slack_samples"), std::string::npos) << what;
  EXPECT_NE(what.find("x23"), std::string::npos) << what;
  EXPECT_NE(what.find("lag 2"), std::string::npos) << what;
  c.params.one_step_mmo.change_slack_samples = 0;
  EXPECT_EQ(ErrorOf([&] { (void)lagged.Tables(c); }), "");
  c.params.one_step_mmo.change_slack_samples = 1;
  EXPECT_EQ(ErrorOf([&] { (void)v.set.Tables(c); }), "");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace anfis
