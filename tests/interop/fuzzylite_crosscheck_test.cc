// Cross-check with fuzzylite 6.0 (Debian's libfuzzylite-dev), issue 5 section 2.1: every case of
// crosscheck_cases.h is exported to .fis and .fll by core/imex, read by fuzzylite's own importers
// (fl::FisImporter, fl::FllImporter) and evaluated by its engine, and compared with our evaluator
// (AnfisModel::Evaluate, runtime/sugeno.h) to 1e-12 relative or 1e-15 absolute.
//
// fuzzylite drops a rule whose firing strength is below its machine epsilon (1e-6 by default:
// fl::Rule::activateWith compares with Op::isGt), which changes the output wherever a rule fires
// weakly; the comparison sets that epsilon to 0 first, as the issue says. Our round trip through
// fuzzylite's *exporters* is also checked: its FLL export (written with full precision) read back
// by our importer gives the same model.
#include <fl/Headers.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "anfis/core/imex/fis_format.h"
#include "anfis/core/imex/fll_format.h"
#include "crosscheck_cases.h"

namespace anfis::interop_test {
namespace {

class Fuzzylite : public ::testing::Test {
 protected:
  void SetUp() override { fl::fuzzylite::setMachEps(0.0); }
  void TearDown() override { fl::fuzzylite::setMachEps(1e-6); }
};

// fuzzylite's output for one input vector (nan when no rule fires).
double Process(fl::Engine& engine, const std::vector<double>& x) {
  for (size_t i = 0; i < x.size(); ++i) engine.getInputVariable(i)->setValue(x[i]);
  engine.process();
  return engine.getOutputVariable(0)->getValue();
}

// Evaluates `engine` at every point of `c` and expects our value; returns the worst relative
// difference (for the log).
double ExpectAgrees(fl::Engine& engine, const CrossCheckCase& c, const std::string& what) {
  EXPECT_EQ(engine.numberOfInputVariables(), c.model.num_inputs()) << what;
  EXPECT_EQ(engine.numberOfOutputVariables(), 1u) << what;
  if (engine.numberOfInputVariables() != c.model.num_inputs()) return INFINITY;
  std::string status;
  EXPECT_TRUE(engine.isReady(&status)) << what << ": " << status;
  double worst = 0.0;
  for (const std::vector<double>& x : c.points) {
    const double ours = c.model.Evaluate(x);
    const double theirs = Process(engine, x);
    EXPECT_NEAR(theirs, ours, Tolerance(ours)) << what << " at point " << (&x - &c.points[0]);
    worst = std::fmax(worst, std::fabs(theirs - ours) / std::fmax(std::fabs(ours), 1e-300));
  }
  return worst;
}

// Every case written by `write` (our .fis or .fll text), read by fuzzylite's `Importer`, evaluated
// by its engine and compared with our evaluator; prints the worst relative difference.
template <typename Importer, typename Write>
void ExpectEveryCaseAgrees(const std::string& ext, Write write) {
  double worst = 0.0;
  for (const CrossCheckCase& c : AllCases(false)) {
    std::unique_ptr<fl::Engine> engine;
    try {
      engine.reset(Importer().fromString(write(c)));
    } catch (const fl::Exception& e) {
      ADD_FAILURE() << c.name << ext << ": fuzzylite refused it: " << e.what();
      continue;
    }
    worst = std::fmax(worst, ExpectAgrees(*engine, c, c.name + ext));
  }
  std::printf("fuzzylite %s: worst relative difference %.3g over all cases\n", ext.c_str(), worst);
}

TEST_F(Fuzzylite, EvaluatesOurFisFilesAsWeDo) {
  ExpectEveryCaseAgrees<fl::FisImporter>(
      ".fis", [](const CrossCheckCase& c) { return imex::WriteFis(c.model, c.options).text; });
}

TEST_F(Fuzzylite, EvaluatesOurFllFilesAsWeDo) {
  ExpectEveryCaseAgrees<fl::FllImporter>(
      ".fll", [](const CrossCheckCase& c) { return imex::WriteFll(c.model, c.options).text; });
}

// With its default epsilon fuzzylite drops weakly firing rules: the same files then give other
// numbers at some rig points. That is why the comparison above sets it to 0 (and what a user
// comparing outputs by hand must know, docs/interop.md).
TEST_F(Fuzzylite, DefaultEpsilonDropsWeakRulesOnRigData) {
  fl::fuzzylite::setMachEps(1e-6);
  size_t differing = 0, points = 0;
  for (const CrossCheckCase& c : ObserverCases()) {
    std::unique_ptr<fl::Engine> engine(fl::FllImporter().fromString(imex::WriteFll(c.model).text));
    for (const std::vector<double>& x : c.points) {
      const double ours = c.model.Evaluate(x);
      differing += std::fabs(Process(*engine, x) - ours) > Tolerance(ours);
      ++points;
    }
  }
  EXPECT_GT(differing, 0u) << "no rig point has a rule firing below 1e-6 (of " << points << ")";
}

// fuzzylite's own FLL exporter, told to write 17 decimals, writes a file our importer reads back
// into the same function: the formats agree in both directions.
TEST_F(Fuzzylite, ItsFllExportReadsBackIntoTheSameModel) {
  for (const CrossCheckCase& c : AllCases(false)) {
    std::unique_ptr<fl::Engine> engine(fl::FllImporter().fromString(imex::WriteFll(c.model).text));
    const int decimals = fl::fuzzylite::decimals();
    fl::fuzzylite::setDecimals(17);
    const std::string theirs = fl::FllExporter().toString(engine.get());
    fl::fuzzylite::setDecimals(decimals);
    const imex::FllImport back = imex::ReadFll(theirs, c.name + " (fuzzylite's export)");
    ASSERT_EQ(back.model.num_rules(), c.model.num_rules()) << c.name;
    for (const std::vector<double>& x : c.points) {
      const double ours = c.model.Evaluate(x);
      EXPECT_NEAR(back.model.Evaluate(x), ours, Tolerance(ours)) << c.name;
    }
  }
}

}  // namespace
}  // namespace anfis::interop_test
