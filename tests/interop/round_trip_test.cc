// Issue 5 section 2.2 on the data the observers are used on: each committed observer (scaled
// inputs) taken JSON -> .fis -> JSON and JSON -> .fll -> JSON evaluates like the original on the
// rig rows of crosscheck_cases.h, to 1e-12 relative. (Bit for bit holds for models with the
// identity scaling, tests/core/imex_*_test.cc; a scaled model comes back as its static copy, which
// differs from the original by the rounding of folding the scaling into the parameters: measured
// here where the observer works, and bounded everywhere by tests/core/imex_test_support.h.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "anfis/core/imex/fis_format.h"
#include "anfis/core/imex/fll_format.h"
#include "anfis/core/model/model_json.h"
#include "crosscheck_cases.h"

namespace anfis::interop_test {
namespace {

TEST(RoundTrip, CommittedObserversAgreeWithTheOriginalOnRigData) {
  double worst = 0.0;
  for (const CrossCheckCase& c : ObserverCases()) {
    const AnfisModel original =
        LoadModel(std::string(ANFIS_SOURCE_DIR) + "/models/observers/" + c.name + ".json");
    const AnfisModel via_fis = imex::ReadFis(imex::WriteFis(original).text, c.name).model;
    const AnfisModel via_fll = imex::ReadFll(imex::WriteFll(original).text, c.name).model;
    for (const std::vector<double>& x : c.points) {
      const double y = original.Evaluate(x);
      EXPECT_NEAR(via_fis.Evaluate(x), y, Tolerance(y)) << c.name << " (.fis)";
      EXPECT_NEAR(via_fll.Evaluate(x), y, Tolerance(y)) << c.name << " (.fll)";
      worst = std::fmax(worst, std::fabs(via_fis.Evaluate(x) - y) / std::fabs(y));
      worst = std::fmax(worst, std::fabs(via_fll.Evaluate(x) - y) / std::fabs(y));
    }
  }
  std::printf("round trip: worst relative difference %.3g on the rig rows\n", worst);
}

}  // namespace
}  // namespace anfis::interop_test
