// The static copy the exchange formats share (core/imex/static_model.h): folding the input
// scaling into MFs and consequents keeps the function (1e-13 relative), the identity scaling
// converts bit for bit, observer metadata is dropped and reported, and the input ranges of a
// hand-built model are c' +- 3 sigma' (or 3 a') in signal units.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "anfis/core/imex/fis_format.h"
#include "anfis/core/imex/fll_format.h"
#include "anfis/core/imex/static_model.h"
#include "anfis/core/model/anfis_model.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/random.h"
#include "support/random_models.h"

namespace anfis::imex {
namespace {

using namespace test;  // NOLINT: the shared helpers of this suite

using runtime::MembershipKind;
using runtime::Partition;

TEST(StaticModel, ScaledModelsKeepTheirFunction) {
  Random rng(41);
  for (int k = 0; k < 40; ++k) {
    const AnfisModel m = RandomModel(rng, k % 2 == 0, true, 0);
    const StaticModel s = ToStaticModel(m);
    const AnfisModel& f = s.model;
    EXPECT_EQ(s.dropped.size(), 1u);
    EXPECT_TRUE(Contains(s.dropped, "input scaling"));
    ASSERT_EQ(f.partition(), m.partition());
    ASSERT_EQ(f.num_rules(), m.num_rules());
    EXPECT_EQ(f.mf_kinds(), m.mf_kinds());
    EXPECT_EQ(f.kind(), ModelKind::kStatic);
    for (size_t i = 0; i < m.num_inputs(); ++i) {
      EXPECT_EQ(f.offset(i), 0.0);
      EXPECT_EQ(f.scale(i), 1.0);
      EXPECT_EQ(f.inputs()[i].name, m.inputs()[i].name);
      EXPECT_EQ(f.mf_count(i), m.mf_count(i));
    }
    const auto box = InputRanges(m);
    for (int t = 0; t < 10000; ++t) {
      const std::vector<double> x = RandomInput(rng, box);
      const double a = m.Evaluate(x), b = f.Evaluate(x);
      ASSERT_LE(std::fabs(a - b), FoldingTolerance(m, x, 1e-13)) << k << ": " << a << " vs " << b;
    }
    // The folded model has the same ranges in signal units.
    const auto folded_box = InputRanges(f);
    for (size_t i = 0; i < box.size(); ++i) {
      EXPECT_NEAR(folded_box[i].first, box[i].first, 1e-12 * (1 + std::fabs(box[i].first)));
      EXPECT_NEAR(folded_box[i].second, box[i].second, 1e-12 * (1 + std::fabs(box[i].second)));
    }
  }
}

TEST(StaticModel, FoldingFollowsTheFormulas) {
  AnfisModel m = AnfisModel::Grid({{"h_cm", "", 0}, {"u_pct", "", 0}}, {1, 1});
  m.set_name("fold");
  m.set_output("q");
  m.set_scaling(0, 10.0, 2.0);
  m.set_scaling(1, 50.0, 25.0);
  m.set_mf(0, 0, MembershipFunction::Gaussian(-1.0, 0.5));
  m.set_mf(1, 0, MembershipFunction::Bell(0.5, 3.0, 1.0));
  m.set_consequent(0, {4.0, 50.0}, 7.0);
  const AnfisModel f = ToStaticModel(m).model;
  // c' = o + s c, sigma' = s sigma, a' = s a, b' = b.
  EXPECT_EQ(f.mf(0, 0).centre, 8.0);
  EXPECT_EQ(f.mf(0, 0).width, 1.0);
  EXPECT_EQ(f.mf(1, 0).centre, 75.0);
  EXPECT_EQ(f.mf(1, 0).width, 12.5);
  EXPECT_EQ(f.mf(1, 0).shape, 3.0);
  // p' = p / s, q' = q - sum p o / s = 7 - 4 * 10 / 2 - 50 * 50 / 25 = -113.
  EXPECT_EQ(f.coefficient(0, 0), 2.0);
  EXPECT_EQ(f.coefficient(0, 1), 2.0);
  EXPECT_EQ(f.constant(0), -113.0);
}

TEST(StaticModel, IdentityScaledModelConvertsBitForBit) {
  Random rng(42);
  for (int k = 0; k < 20; ++k) {
    AnfisModel m = RandomModel(rng, k % 2 == 0, false, 0);
    const StaticModel s = ToStaticModel(m);
    EXPECT_TRUE(s.dropped.empty());
    EXPECT_EQ(s.model.partition(), m.partition());
    ASSERT_EQ(s.model.mf_params().size(), m.mf_params().size());
    ASSERT_EQ(s.model.consequents().size(), m.consequents().size());
    EXPECT_EQ(std::memcmp(s.model.mf_params().data(), m.mf_params().data(),
                          m.mf_params().size() * sizeof(double)),
              0);
    EXPECT_EQ(std::memcmp(s.model.consequents().data(), m.consequents().data(),
                          m.consequents().size() * sizeof(double)),
              0);
    EXPECT_EQ(s.model.mf_kinds(), m.mf_kinds());
    EXPECT_EQ(s.model.name(), m.name());
    EXPECT_EQ(s.model.output(), m.output());
    const auto box = InputRanges(m);
    for (int t = 0; t < 1000; ++t) {
      const std::vector<double> x = RandomInput(rng, box);
      ASSERT_EQ(s.model.Evaluate(x), m.Evaluate(x));
    }
  }
}

TEST(StaticModel, ProvenanceAloneIsReported) {
  Random rng(43);
  AnfisModel m = RandomModel(rng, true, false, 0);
  m.mutable_provenance()["rmse"] = 0.5;
  const StaticModel s = ToStaticModel(m);
  EXPECT_EQ(s.dropped, std::vector<std::string>{"training provenance"});
  EXPECT_TRUE(s.model.provenance().empty());
}

TEST(StaticModel, ObserverMetadataIsDroppedAndReported) {
  AnfisModel m = AnfisModel::Scatter(
      {{"h3_cm[k-1]", "h3_cm", 1}, {"u1_pct[k-1]", "u1_pct", 1}, {"self[k-1]", kSelfSignal, 1}}, 3);
  m.set_name("x23");
  m.set_kind(ModelKind::kObserver);
  m.set_output("h2_cm");
  m.set_sample_time_s(0.5);
  m.set_scaling(0, 20.0, 10.0);
  m.mutable_provenance()["seed"] = 42;
  const StaticModel s = ToStaticModel(m);
  ASSERT_EQ(s.dropped.size(), 4u);
  EXPECT_NE(s.dropped[0].find("input scaling"), std::string::npos);
  EXPECT_NE(s.dropped[1].find("observer structure"), std::string::npos);
  EXPECT_NE(s.dropped[1].find("h3_cm[k-1], u1_pct[k-1], self[k-1]"), std::string::npos);
  EXPECT_EQ(s.dropped[2], "observer sample time 0.5 s");
  EXPECT_EQ(s.dropped[3], "training provenance");
  const AnfisModel& f = s.model;
  EXPECT_EQ(f.kind(), ModelKind::kStatic);
  EXPECT_EQ(f.sample_time_s(), 0.0);
  EXPECT_EQ(f.output(), "h2_cm");
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(f.inputs()[i].name, m.inputs()[i].name);
    EXPECT_TRUE(f.inputs()[i].signal.empty());
    EXPECT_EQ(f.inputs()[i].lag, 0);
  }
  EXPECT_TRUE(f.IsValid(nullptr));
  // The observer's forward pass is unchanged by dropping its metadata.
  Random rng(44);
  for (int t = 0; t < 1000; ++t) {
    const std::vector<double> x = RandomInput(rng, InputRanges(m));
    EXPECT_LE(std::fabs(m.Evaluate(x) - f.Evaluate(x)), FoldingTolerance(m, x, 1e-13));
  }
}

TEST(StaticModel, InvalidModelIsRefused) {
  AnfisModel m = AnfisModel::Grid({{"a", "", 0}}, {1});
  m.set_output("y");  // no name
  EXPECT_THROW(ToStaticModel(m), Error);
}

TEST(InputRanges, HandBuiltModel) {
  // Input 0 (offset 10, scale 2): a Gaussian at z = -1 (x = 8, sigma' = 1) and a bell at z = 2
  // (x = 14, a' = 2): [8 - 3, 14 + 6] = [5, 20]. Input 1 (identity): Gaussians c = 0, sigma =
  // 0.25 and c = 1, sigma = 2: [-0.75, 0.75] and [-5, 7], so [-5, 7].
  AnfisModel m = AnfisModel::Grid({{"a", "", 0}, {"b", "", 0}}, {2, 2});
  m.set_scaling(0, 10.0, 2.0);
  m.set_mf(0, 0, MembershipFunction::Gaussian(-1.0, 0.5));
  m.set_mf(0, 1, MembershipFunction::Bell(1.0, 2.0, 2.0));
  m.set_mf(1, 0, MembershipFunction::Gaussian(0.0, 0.25));
  m.set_mf(1, 1, MembershipFunction::Gaussian(1.0, 2.0));
  const auto ranges = InputRanges(m);
  ASSERT_EQ(ranges.size(), 2u);
  EXPECT_EQ(ranges[0].first, 5.0);
  EXPECT_EQ(ranges[0].second, 20.0);
  EXPECT_EQ(ranges[1].first, -5.0);
  EXPECT_EQ(ranges[1].second, 7.0);
  // A scatter input covers all of its rules' MFs: c = 3, 1, -2 with sigma 1: [-5, 6].
  AnfisModel s = AnfisModel::Scatter({{"a", "", 0}}, 3);
  s.set_mf(0, 0, MembershipFunction::Gaussian(3.0, 1.0));
  s.set_mf(0, 1, MembershipFunction::Gaussian(1.0, 1.0));
  s.set_mf(0, 2, MembershipFunction::Gaussian(-2.0, 1.0));
  const auto r = InputRanges(s);
  EXPECT_EQ(r.at(0).first, -5.0);
  EXPECT_EQ(r.at(0).second, 6.0);
}

TEST(ExportRanges, GivenRangesAreCheckedAndWrittenElseTheHull) {
  AnfisModel m = AnfisModel::Grid({{"a", "", 0}, {"b", "", 0}}, {1, 1});
  m.set_name("m");
  m.set_output("y");
  m.set_mf(0, 0, MembershipFunction::Gaussian(0.0, 1.0));
  m.set_mf(1, 0, MembershipFunction::Gaussian(5.0, 2.0));
  EXPECT_EQ(ExportRanges(m, {}), InputRanges(m));
  const std::vector<std::pair<double, double>> given = {{-0.5, 0.25}, {4.0, 4.0}};
  EXPECT_EQ(ExportRanges(m, {given}), given);
  // Written as given (a zero-width range is widened by one ulp each way: .fis needs lo < hi).
  const std::string fis = WriteFis(m, {given}).text;
  EXPECT_NE(fis.find("Range=[-0.5 0.25]"), std::string::npos) << fis;
  EXPECT_NE(fis.find("Range=[3.9999999999999996 4.0000000000000009]"), std::string::npos) << fis;
  EXPECT_NE(WriteFll(m, {given}).text.find("range: -0.5 0.25"), std::string::npos);

  ExpectError([&] { ExportRanges(m, {{{0.0, 1.0}}}); }, "input_ranges", "2 inputs");
  ExpectError(
      [&] {
        ExportRanges(m, {{{0.0, 1.0}, {2.0, 1.0}}});
      },
      "input_ranges/1", "\"b\" must be finite with min <= max");
  ExpectError(
      [&] {
        ExportRanges(m, {{{0.0, INFINITY}, {0.0, 1.0}}});
      },
      "input_ranges/0", "finite");
  ExpectError([&] { WriteFis(m, {{{NAN, 1.0}, {0.0, 1.0}}}); }, "input_ranges/0", "finite");
}

}  // namespace
}  // namespace anfis::imex
