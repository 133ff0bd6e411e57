// The fast path of the forward pass (runtime/sugeno_fast.h) against the reference SugenoEvaluate
// (runtime/sugeno.h): 10^5 random inputs on each committed observer in double and float, a grid
// model, far-out and extreme finite inputs (+-1e300, denormals, huge and tiny widths and scales),
// and which models get reciprocals at all.
#include "anfis/runtime/sugeno_fast.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "anfis/core/model/anfis_model.h"
#include "anfis/core/model/model_json.h"
#include "anfis/core/util/random.h"
#include "anfis/runtime/sugeno.h"

namespace anfis::runtime {
namespace {

const char* const kObservers[] = {"x12", "x13", "x21", "x23", "x31", "x32"};

// A model in scalar T over its own vectors, with its reciprocals.
template <typename T>
struct Model {
  Partition partition = Partition::kScatter;
  std::size_t n = 0, rules = 0;
  std::vector<std::size_t> counts;
  std::vector<MembershipKind> kinds;
  std::vector<T> params, offsets, scales, consequents;
  std::vector<T> inv_scales, inv_widths;
  std::vector<bool> valve;  // input i is u1 or u2 (%), else a level or the estimate (cm)

  SugenoView<T> View() const {
    return {partition,
            n,
            rules,
            counts.empty() ? nullptr : counts.data(),
            kinds.data(),
            params.data(),
            offsets.data(),
            scales.data(),
            consequents.data()};
  }
  // Recomputes the reciprocals; false when the model has none.
  bool Reciprocals() {
    inv_scales.assign(n, T(0));
    inv_widths.assign(kinds.size(), T(0));
    return ComputeSugenoReciprocals(View(), inv_scales.data(), inv_widths.data());
  }
  SugenoReciprocals<T> Rec() const { return {inv_scales.data(), inv_widths.data()}; }
  std::size_t WorkspaceSize() const { return SugenoWorkspaceSize(n, kinds.size(), rules); }
};

// A committed observer; float holds the nearest floats of the JSON values (as generated float
// code does) and the nearest floats of the double reciprocals (as the emitter prints them).
template <typename T>
Model<T> Committed(const std::string& name) {
  const AnfisModel m =
      LoadModel(std::string(ANFIS_SOURCE_DIR) + "/models/observers/" + name + ".json");
  const SugenoView<double> v = m.View();
  Model<T> out;
  out.partition = v.partition;
  out.n = v.num_inputs;
  out.rules = v.num_rules;
  const std::size_t mfs = SugenoNumMfs(v);
  out.kinds.assign(v.mf_kinds, v.mf_kinds + mfs);
  auto copy = [](const double* p, std::size_t count) { return std::vector<T>(p, p + count); };
  out.params = copy(v.mf_params, mfs * kMembershipParamStride);
  out.offsets = copy(v.input_offsets, out.n);
  out.scales = copy(v.input_scales, out.n);
  out.consequents = copy(v.consequents, out.rules * SugenoConsequentStride(out.n));
  std::vector<double> inv_scales(out.n), inv_widths(mfs);
  EXPECT_TRUE(ComputeSugenoReciprocals(v, inv_scales.data(), inv_widths.data())) << name;
  out.inv_scales = copy(inv_scales.data(), out.n);
  out.inv_widths = copy(inv_widths.data(), mfs);
  for (const ModelInput& in : m.inputs()) {
    out.valve.push_back(in.signal == "u1_pct" || in.signal == "u2_pct");
  }
  return out;
}

struct Difference {
  double y = 0, wbar = 0;
};

// Both paths on the same input; statuses must agree and a successful output be finite.
template <typename T>
Difference Compare(const Model<T>& m, const std::vector<T>& x) {
  std::vector<T> ws_ref(m.WorkspaceSize()), ws_fast(m.WorkspaceSize());
  T y_ref = T(-1234), y_fast = T(-1234);
  const SugenoStatus ref = SugenoEvaluate(m.View(), x.data(), ws_ref.data(), &y_ref);
  const SugenoStatus fast =
      SugenoEvaluateFast(m.View(), m.Rec(), x.data(), ws_fast.data(), &y_fast);
  EXPECT_EQ(fast, ref);
  Difference d;
  if (fast != SugenoStatus::kOk) {
    EXPECT_EQ(y_fast, T(-1234));  // untouched
    return d;
  }
  EXPECT_TRUE(std::isfinite(y_fast));
  d.y = std::fabs(double(y_fast) - double(y_ref));
  const T* w_ref = SugenoNormalizedFiringStrengths(m.View(), ws_ref.data());
  const T* w_fast = SugenoNormalizedFiringStrengths(m.View(), ws_fast.data());
  for (std::size_t r = 0; r < m.rules; ++r) {
    d.wbar = std::fmax(d.wbar, std::fabs(double(w_fast[r]) - double(w_ref[r])));
  }
  return d;
}

// 10^5 inputs. Operating range: levels and estimates uniform in the estimate band, -10 ... 70 cm,
// valves in 0 ... 100 %. Far: every scaled input z uniform in [-3, 4], i.e. levels of -160 ...
// 220 cm, where most MFs are dozens of widths away (log-memberships of -1e6 for x21's and x23's
// MFs of width 0.001) and the roundings of 1 / sigma weigh in proportion.
enum class Range { kOperating, kFar };
template <typename T>
Difference WorstOnRandomInputs(const Model<T>& m, Range range, std::uint64_t seed) {
  Random rng(seed);
  std::vector<T> x(m.n);
  Difference worst;
  for (int k = 0; k < 100000; ++k) {
    for (std::size_t i = 0; i < m.n; ++i) {
      if (range == Range::kFar) {
        x[i] = T(double(m.offsets[i]) + double(m.scales[i]) * rng.Uniform(-3.0, 4.0));
      } else {
        x[i] =
            T(m.valve.empty() || !m.valve[i] ? rng.Uniform(-10.0, 70.0) : rng.Uniform(0.0, 100.0));
      }
    }
    const Difference d = Compare(m, x);
    worst.y = std::fmax(worst.y, d.y);
    worst.wbar = std::fmax(worst.wbar, d.wbar);
  }
  return worst;
}

TEST(SugenoFast, CommittedObserversGetTheirExactReciprocals) {
  for (const char* name : kObservers) {
    SCOPED_TRACE(name);
    Model<double> m = Committed<double>(name);
    ASSERT_TRUE(m.Reciprocals());
    for (std::size_t i = 0; i < m.n; ++i) EXPECT_EQ(m.inv_scales[i], 1.0 / m.scales[i]);
    for (std::size_t k = 0; k < m.kinds.size(); ++k) {
      EXPECT_EQ(m.inv_widths[k], 1.0 / m.params[k * kMembershipParamStride + kMfWidth]);
    }
    EXPECT_TRUE(SugenoReciprocalsMatch(m.View(), m.Rec()));
    // The float tables (nearest floats of the double reciprocals) pass the float check too.
    const Model<float> f = Committed<float>(name);
    EXPECT_TRUE(SugenoReciprocalsMatch(f.View(), f.Rec()));
  }
}

TEST(SugenoFast, DoubleMatchesSugenoEvaluateOnTheCommittedObservers) {
  double worst = 0;
  std::uint64_t seed = 100;
  for (const char* name : kObservers) {
    const Model<double> m = Committed<double>(name);
    const Difference near = WorstOnRandomInputs(m, Range::kOperating, ++seed);
    const Difference far = WorstOnRandomInputs(m, Range::kFar, ++seed);
    std::printf(
        "%s double: max |fast - reference| %.3g cm (operating range), %.3g cm (far); "
        "wbar %.3g, %.3g\n",
        name, near.y, far.y, near.wbar, far.wbar);
    // Measured: up to 7e-13 cm in the operating range, 3e-11 cm far out (x21).
    EXPECT_LE(near.y, 1e-12) << name;
    EXPECT_LE(near.wbar, 1e-13) << name;
    EXPECT_LE(far.y, 1e-10) << name;
    EXPECT_LE(far.wbar, 1e-11) << name;
    worst = std::fmax(worst, near.y);
  }
  RecordProperty("worst_double_difference_cm", std::to_string(worst));
}

TEST(SugenoFast, FloatMatchesSugenoEvaluateOnTheCommittedObservers) {
  std::uint64_t seed = 200;
  for (const char* name : kObservers) {
    const Model<float> m = Committed<float>(name);
    const Difference near = WorstOnRandomInputs(m, Range::kOperating, ++seed);
    std::printf("%s float: max |fast - reference| %.3g cm, wbar %.3g\n", name, near.y, near.wbar);
    // Both are float computations of the same real number: a few float roundings of terms of up
    // to about 100 cm that cancel (see generated_tables_test.cc); the float reference itself is
    // 3.5e-4 cm from the double one (dedicated_observer_test.cc). Measured: up to 1e-3 cm.
    EXPECT_LE(near.y, 3e-3) << name;
    EXPECT_LE(near.wbar, 1e-4) << name;
    EXPECT_GT(near.y, 0.0) << name;  // the two paths really round differently
  }
}

// A grid partition (none among the committed models): 3 x 2 x 4 Gaussians, 24 rules.
TEST(SugenoFast, GridModelMatchesSugenoEvaluate) {
  Random rng(7);
  Model<double> m;
  m.partition = Partition::kGrid;
  m.counts = {3, 2, 4};
  m.n = 3;
  m.rules = 24;
  for (std::size_t i = 0; i < m.n; ++i) {
    m.offsets.push_back(rng.Uniform(-5, 5));
    m.scales.push_back(rng.Uniform(40, 100));  // as the observers': z of about -0.3 ... 1.9
    for (std::size_t j = 0; j < m.counts[i]; ++j) {
      m.kinds.push_back(MembershipKind::kGaussian);
      m.params.insert(m.params.end(), {rng.Uniform(-0.2, 1.2), rng.Uniform(0.05, 0.7), 0.0});
    }
  }
  for (std::size_t k = 0; k < m.rules * (m.n + 1); ++k)
    m.consequents.push_back(rng.Uniform(-60, 60));
  ASSERT_TRUE(m.Reciprocals());
  const Difference d = WorstOnRandomInputs(m, Range::kOperating, 8);
  std::printf("grid double: max |fast - reference| %.3g, wbar %.3g\n", d.y, d.wbar);
  EXPECT_LE(d.y, 1e-12);
  EXPECT_LE(d.wbar, 1e-13);
}

// Extreme finite inputs on models with extreme widths and scales: finite outputs, the reference's
// status (consequents of 1e300 at the input limit overflow both paths to kNonFinite).
template <typename T>
void ExpectExtremesAreFinite() {
  using L = std::numeric_limits<T>;
  const T huge = sizeof(T) == sizeof(double) ? T(1e300) : T(1e38);
  const T values[] = {huge,     -huge, L::max(), -L::max(), L::denorm_min(), -L::denorm_min(),
                      L::min(), T(0),  T(-0.0),  T(1e-30),  T(37.5),         T(-1e10)};
  // Widths and scales multiplied by these (centres too), as far as their reciprocals stay normal:
  // the committed widths are 1e-3 ... 2.4e4, the scales 50 ... 100.
  const T width_scale[] = {T(1), sizeof(T) == sizeof(double) ? T(1e300) : T(1e33),
                           sizeof(T) == sizeof(double) ? T(1e-300) : T(1e-30)};
  Random rng(sizeof(T));
  long evaluations = 0, non_finite = 0;
  for (const char* name : {"x23", "x12"}) {
    for (T w : width_scale) {
      for (T s : width_scale) {
        for (const bool huge_consequents : {false, true}) {
          Model<T> m = Committed<T>(name);
          for (std::size_t k = 0; k < m.kinds.size(); ++k) {
            m.params[k * kMembershipParamStride + kMfWidth] *= w;
            m.params[k * kMembershipParamStride + kMfCentre] *= w;
          }
          for (T& v : m.scales) v *= s;
          if (huge_consequents) {
            for (T& v : m.consequents) v = v > T(0) ? huge : -huge;
          }
          ASSERT_TRUE(m.Reciprocals()) << name << " widths x" << w << " scales x" << s;
          std::vector<T> x(m.n);
          for (int k = 0; k < 2000; ++k) {
            for (T& v : x) v = values[rng.UniformInt(0, std::size(values) - 1)];
            std::vector<T> ws(m.WorkspaceSize());
            T y = T(-1234);
            const SugenoStatus status =
                SugenoEvaluateFast(m.View(), m.Rec(), x.data(), ws.data(), &y);
            ++evaluations;
            if (status == SugenoStatus::kOk) {
              ASSERT_TRUE(std::isfinite(y)) << name;
              for (std::size_t i = 0; i < m.n + m.rules; ++i) ASSERT_TRUE(std::isfinite(ws[i]));
            } else {
              ASSERT_EQ(status, SugenoStatus::kNonFinite) << name;
              ASSERT_TRUE(huge_consequents) << name;  // only overflowing consequents fail
              ASSERT_EQ(y, T(-1234));
              ++non_finite;
            }
            Compare(m, x);  // the same status as the reference
          }
        }
      }
    }
  }
  std::printf("%s: %ld extreme evaluations, %ld kNonFinite (all with consequents of +-%g)\n",
              sizeof(T) == sizeof(double) ? "double" : "float", evaluations, non_finite,
              double(huge));
  EXPECT_GT(non_finite, 0);
  EXPECT_LT(non_finite, evaluations);
}

TEST(SugenoFast, ExtremeFiniteInputsGiveFiniteOutputsDouble) { ExpectExtremesAreFinite<double>(); }
TEST(SugenoFast, ExtremeFiniteInputsGiveFiniteOutputsFloat) { ExpectExtremesAreFinite<float>(); }

TEST(SugenoFast, NonFiniteInputsAndMissingReciprocalsAreStatuses) {
  const Model<double> m = Committed<double>("x31");
  std::vector<double> x(m.n, 0.5);
  std::vector<double> ws(m.WorkspaceSize());
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    x[2] = bad;
    double y = -1;
    EXPECT_EQ(SugenoEvaluateFast(m.View(), m.Rec(), x.data(), ws.data(), &y),
              SugenoStatus::kNonFiniteInput);
    EXPECT_EQ(y, -1);
  }
  x[2] = 0.5;
  double y = -1;
  EXPECT_EQ(SugenoEvaluateFast(m.View(), SugenoReciprocals<double>{nullptr, m.inv_widths.data()},
                               x.data(), ws.data(), &y),
            SugenoStatus::kInvalidModel);
  SugenoView<double> v = m.View();
  v.num_rules = 0;
  EXPECT_EQ(SugenoEvaluateFast(v, m.Rec(), x.data(), ws.data(), &y), SugenoStatus::kInvalidModel);
  EXPECT_EQ(y, -1);
  EXPECT_EQ(SugenoEvaluateFast(m.View(), m.Rec(), x.data(), ws.data(), &y), SugenoStatus::kOk);
  EXPECT_NE(y, -1);
}

TEST(SugenoFast, IsReciprocalOfAdmitsRoundedReciprocalsOnly) {
  Random rng(3);
  for (int k = 0; k < 100000; ++k) {
    const double v = std::pow(10.0, rng.Uniform(-300, 300));
    ASSERT_TRUE(IsReciprocalOf(1.0 / v, v)) << v;
    const double vf = std::pow(10.0, rng.Uniform(-37, 37));
    ASSERT_TRUE(IsReciprocalOf(float(1.0 / vf), float(vf))) << vf;  // the emitter's float
    ASSERT_TRUE(IsReciprocalOf(1.0f / float(vf), float(vf))) << vf;
  }
  EXPECT_FALSE(IsReciprocalOf(0.5 * (1 + 1e-14), 2.0));  // another model's value
  EXPECT_FALSE(IsReciprocalOf(0.25, 2.0));
  EXPECT_FALSE(IsReciprocalOf(0.0, 2.0));
  EXPECT_FALSE(IsReciprocalOf(-0.5, -2.0));
  EXPECT_FALSE(IsReciprocalOf(std::numeric_limits<double>::infinity(), 0.0));
  EXPECT_FALSE(IsReciprocalOf(std::numeric_limits<double>::quiet_NaN(), 2.0));
  // A denormal value (or reciprocal) has lost the precision the fast path counts on.
  const double dmin = std::numeric_limits<double>::denorm_min();
  EXPECT_FALSE(IsReciprocalOf(1.0 / (dmin * 4096), dmin * 4096));
  EXPECT_FALSE(
      IsReciprocalOf(1.0 / std::numeric_limits<double>::max(), std::numeric_limits<double>::max()));
}

// No reciprocals, so SugenoEvaluate stays in charge: a bell MF, a width or a scale whose
// reciprocal is not a normal number. And reciprocals of another model do not match.
TEST(SugenoFast, ModelsWithoutUsableReciprocals) {
  const Model<double> base = Committed<double>("x13");
  const std::size_t w1 = 4 * kMembershipParamStride + kMfWidth;  // MF 4's width
  auto without = [&](auto edit) {
    Model<double> m = base;
    edit(&m);
    return !m.Reciprocals() && !SugenoReciprocalsMatch(m.View(), base.Rec());
  };
  EXPECT_TRUE(without([](Model<double>* m) {
    m->kinds[5] = MembershipKind::kGeneralizedBell;
    m->params[5 * kMembershipParamStride + kMfShape] = 2.0;
  }));
  EXPECT_TRUE(without([&](Model<double>* m) { m->params[w1] = 1e-310; }));   // 1 / w = inf
  EXPECT_TRUE(without([&](Model<double>* m) { m->params[w1] = 1.5e308; }));  // 1 / w denormal
  EXPECT_TRUE(without([](Model<double>* m) { m->scales[1] = 1e-310; }));
  EXPECT_TRUE(without([&](Model<double>* m) { m->params[w1] = 0.0; }));  // invalid model
  // Reciprocals that are not this model's, or half of them.
  Model<double> other = base;
  other.inv_widths[7] *= 1.01;
  EXPECT_FALSE(SugenoReciprocalsMatch(other.View(), other.Rec()));
  other = base;
  other.inv_scales[0] = 1.0 / (2 * base.scales[0]);
  EXPECT_FALSE(SugenoReciprocalsMatch(other.View(), other.Rec()));
  EXPECT_FALSE(SugenoReciprocalsMatch(base.View(), {base.inv_scales.data(), nullptr}));
  EXPECT_FALSE(SugenoReciprocalsMatch(base.View(), {nullptr, base.inv_widths.data()}));
  EXPECT_TRUE(SugenoReciprocalsMatch(base.View(), base.Rec()));
}

}  // namespace
}  // namespace anfis::runtime
