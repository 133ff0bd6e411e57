// The compiled output of `anfis emit --model` (codegen/model_emitter.h, built by
// anfis_generated_model in tests/codegen/CMakeLists.txt with -Werror -fno-exceptions -fno-rtti)
// against the interpreter, AnfisModel::Evaluate: an observer (models/observers/x23.json, scatter, 7
// regressors) on its regressor vectors from the rig logs in data/ plus random inputs in and far
// beyond the operating range, and a static grid model (models/examples/static_grid.json) on the
// logs' levels. Double: within 1e-12 relative to the size of the terms of eq. (15) (TermScale:
// the output itself may cancel to near 0), bit-identical to the interpreter's fast path; float:
// within the 2e-2 cm bound of the generated FDI's float tables (generated_tables_test.cc). Also:
// the compiled header is exactly the emitter's text, the tables are the model's numbers bit for
// bit, and the emitter's footprint is the sizeof of what was compiled.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "anfis/codegen/model_emitter.h"
#include "anfis/core/model/model_json.h"
#include "anfis/core/model/observer_data.h"
#include "anfis/core/util/atomic_file.h"
#include "anfis/runtime/sugeno.h"
#include "anfis/runtime/sugeno_fast.h"
#include "static_float_model.h"  // namespace gen_static_float
#include "static_model.h"        // namespace gen_static
#include "x23_float_model.h"     // namespace gen_x23_float
#include "x23_model.h"           // namespace anfis_model (the golden build)

namespace anfis {
namespace {

using runtime::SugenoStatus;

const char kX23[] = "models/observers/x23.json";
const char kStatic[] = "models/examples/static_grid.json";

std::vector<std::string> LogPaths() {
  return {"data/openloop-test-seed201.csv", "data/openloop-validation-seed101.csv",
          "data/closedloop-validation-no-fault.csv",
          "data/closedloop-validation-stuck-at-maximum.csv"};
}

// Input vectors of a model, row-major: the regressors of an observer (series-parallel form,
// observer_data.h) or the named columns of a static model, read from the rig logs.
std::vector<double> LogInputs(const AnfisModel& m) {
  const std::vector<SourcedLog> logs = ReadLogs(LogPaths());
  if (m.kind() == ModelKind::kObserver) {
    return MakeSeriesParallelData(m.output(), ModelRegressors(m), logs).data.x;
  }
  std::vector<double> x;
  for (const SourcedLog& l : logs) {
    for (std::size_t k = 0; k < l.log.rows(); ++k) {
      for (const ModelInput& in : m.inputs()) x.push_back(l.log.Column(in.name)[k]);
    }
  }
  return x;
}

// Random inputs with z = (x - offset) / scale uniform in [z_lo, z_hi].
std::vector<double> RandomInputs(const AnfisModel& m, std::size_t count, double z_lo, double z_hi,
                                 unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> z(z_lo, z_hi);
  std::vector<double> x;
  for (std::size_t k = 0; k < count; ++k) {
    for (std::size_t i = 0; i < m.num_inputs(); ++i) x.push_back(m.offset(i) + m.scale(i) * z(rng));
  }
  return x;
}

struct Errors {
  double max_relative = 0, max_absolute = 0;
  double max_scaled = 0;  // |difference| / TermScale
  std::size_t count = 0;
};

constexpr double kRelative = 1e-12;

// The size of the terms of eq. (15) at x: sum_r wbar_r |f_r|. A rounding difference between two
// evaluations of y = sum_r wbar_r f_r is relative to this, not to |y|: an observer's consequents
// reach 50-100 cm and cancel (generated_tables_test.cc), so y itself may be near 0 (x23 gives
// y = -4e-4 cm from terms of about 1 cm).
double TermScale(const AnfisModel& m, const std::vector<double>& x) {
  const std::vector<double> wbar = m.NormalizedFiringStrengths(x);
  double sum = 0;
  for (std::size_t r = 0; r < m.num_rules(); ++r) {
    double f = m.constant(r);
    for (std::size_t i = 0; i < m.num_inputs(); ++i) {
      f += m.coefficient(r, i) * (x[i] - m.offset(i)) / m.scale(i);
    }
    sum += wbar[r] * std::fabs(f);
  }
  return sum;
}

// Double: the generated Evaluate (both overloads) against AnfisModel::Evaluate (SugenoEvaluate)
// on every row, within 1e-12 relative to the size of the terms of eq. (15) (TermScale; or 1e-15
// absolute), and bit for bit against the interpreter's own fast path (SugenoEvaluateFast over the
// model's std::vector tables and ComputeSugenoReciprocals, what the FDI's interpreter runs): same
// code, same numbers. The relative error to |y| is printed as well.
template <typename Eval, typename EvalStack>
Errors CompareDouble(const AnfisModel& m, const std::vector<double>& xs, std::size_t ws_size,
                     Eval eval, EvalStack eval_stack) {
  Errors e;
  const std::size_t n = m.num_inputs();
  const runtime::SugenoView<double> v = m.View();
  std::vector<double> ws(ws_size), x(n), inv_scales(n), inv_widths(m.num_mfs());
  const bool fast = runtime::ComputeSugenoReciprocals(v, inv_scales.data(), inv_widths.data());
  EXPECT_TRUE(fast) << m.name();
  const runtime::SugenoReciprocals<double> rec{inv_scales.data(), inv_widths.data()};
  for (std::size_t row = 0; row * n < xs.size(); ++row) {
    std::copy(xs.begin() + row * n, xs.begin() + (row + 1) * n, x.begin());
    const double y_ref = m.Evaluate(x);
    double y = 0, y_stack = 0, y_fast = 0;
    EXPECT_EQ(eval(x.data(), ws.data(), &y), SugenoStatus::kOk) << "row " << row;
    EXPECT_EQ(eval_stack(x.data(), &y_stack), SugenoStatus::kOk) << "row " << row;
    EXPECT_EQ(runtime::SugenoEvaluateFast(v, rec, x.data(), ws.data(), &y_fast), SugenoStatus::kOk);
    EXPECT_EQ(y_stack, y) << "row " << row;  // same code, same bits
    EXPECT_EQ(y_fast, y) << "row " << row;
    const double d = std::fabs(y - y_ref);
    const double scale = TermScale(m, x);
    EXPECT_TRUE(d <= kRelative * scale || d <= 1e-15)
        << m.name() << " row " << row << ": " << y << " vs " << y_ref << " (terms " << scale << ")";
    e.max_scaled = std::max(e.max_scaled, d / scale);
    e.max_absolute = std::max(e.max_absolute, d);
    if (y_ref != 0) e.max_relative = std::max(e.max_relative, d / std::fabs(y_ref));
    ++e.count;
  }
  return e;
}

// Float: the float build on the float-rounded inputs against the double interpreter on the same
// (float-representable) inputs.
template <typename Eval>
Errors CompareFloat(const AnfisModel& m, const std::vector<double>& xs, std::size_t ws_size,
                    Eval eval) {
  Errors e;
  const std::size_t n = m.num_inputs();
  std::vector<float> ws(ws_size), xf(n);
  std::vector<double> x(n);
  for (std::size_t row = 0; row * n < xs.size(); ++row) {
    for (std::size_t i = 0; i < n; ++i) {
      xf[i] = static_cast<float>(xs[row * n + i]);
      x[i] = static_cast<double>(xf[i]);
    }
    const double y_ref = m.Evaluate(x);
    float y = 0;
    EXPECT_EQ(eval(xf.data(), ws.data(), &y), SugenoStatus::kOk) << "row " << row;
    const double d = std::fabs(static_cast<double>(y) - y_ref);
    e.max_absolute = std::max(e.max_absolute, d);
    if (y_ref != 0) e.max_relative = std::max(e.max_relative, d / std::fabs(y_ref));
    ++e.count;
  }
  return e;
}

// The bound of the generated FDI's float observers (generated_tables_test.cc): levels of 0-70 cm
// with consequents that cancel; here for x23 in cm and the static model in cm^3/s.
constexpr double kFloatBound = 2e-2;

TEST(GeneratedModel, ObserverDoubleMatchesTheInterpreter) {
  const AnfisModel m = LoadModel(kX23);
  ASSERT_EQ(m.kind(), ModelKind::kObserver);
  auto eval = [](const double* x, double* ws, double* y) {
    return anfis_model::Evaluate(x, ws, y);
  };
  auto eval_stack = [](const double* x, double* y) { return anfis_model::Evaluate(x, y); };
  const std::size_t ws = anfis_model::kWorkspaceSize;
  const Errors logs = CompareDouble(m, LogInputs(m), ws, eval, eval_stack);
  const Errors in_range =
      CompareDouble(m, RandomInputs(m, 100000, -0.25, 1.25, 11), ws, eval, eval_stack);
  const Errors far = CompareDouble(m, RandomInputs(m, 20000, -50, 50, 12), ws, eval, eval_stack);
  std::printf(
      "x23 double: %zu log regressor vectors, max |d| / terms %.3g (rel %.3g, abs %.3g cm); "
      "%zu random in range, %.3g (rel %.3g); %zu far out, %.3g (rel %.3g)\n",
      logs.count, logs.max_scaled, logs.max_relative, logs.max_absolute, in_range.count,
      in_range.max_scaled, in_range.max_relative, far.count, far.max_scaled, far.max_relative);
  EXPECT_GT(logs.count, 20000u);
}

TEST(GeneratedModel, StaticDoubleMatchesTheInterpreter) {
  const AnfisModel m = LoadModel(kStatic);
  ASSERT_EQ(m.kind(), ModelKind::kStatic);
  auto eval = [](const double* x, double* ws, double* y) { return gen_static::Evaluate(x, ws, y); };
  auto eval_stack = [](const double* x, double* y) { return gen_static::Evaluate(x, y); };
  const std::size_t ws = gen_static::kWorkspaceSize;
  const Errors logs = CompareDouble(m, LogInputs(m), ws, eval, eval_stack);
  const Errors in_range =
      CompareDouble(m, RandomInputs(m, 100000, -1.5, 1.5, 13), ws, eval, eval_stack);
  const Errors far = CompareDouble(m, RandomInputs(m, 20000, -50, 50, 14), ws, eval, eval_stack);
  std::printf(
      "static_grid double: %zu log rows, max |d| / terms %.3g (rel %.3g); %zu random in range, "
      "%.3g (rel %.3g); %zu far out, %.3g (rel %.3g)\n",
      logs.count, logs.max_scaled, logs.max_relative, in_range.count, in_range.max_scaled,
      in_range.max_relative, far.count, far.max_scaled, far.max_relative);
  EXPECT_GT(logs.count, 20000u);
}

TEST(GeneratedModel, FloatBuildsStayWithinTheFloatBound) {
  const AnfisModel x23 = LoadModel(kX23), st = LoadModel(kStatic);
  const Errors e_x23 = CompareFloat(
      x23, LogInputs(x23), gen_x23_float::kWorkspaceSize,
      [](const float* x, float* ws, float* y) { return gen_x23_float::Evaluate(x, ws, y); });
  const Errors e_st = CompareFloat(
      st, LogInputs(st), gen_static_float::kWorkspaceSize,
      [](const float* x, float* ws, float* y) { return gen_static_float::Evaluate(x, ws, y); });
  std::printf("float: x23 max |error| %.3g cm (rel %.3g), static_grid %.3g (rel %.3g)\n",
              e_x23.max_absolute, e_x23.max_relative, e_st.max_absolute, e_st.max_relative);
  EXPECT_LT(e_x23.max_absolute, kFloatBound);
  EXPECT_LT(e_st.max_absolute, kFloatBound);
  EXPECT_GT(e_x23.max_absolute, 0.0);  // the float build really is float
  EXPECT_GT(e_st.max_absolute, 0.0);
}

TEST(GeneratedModel, NonFiniteInputIsAStatusAndLeavesTheOutput) {
  double x[anfis_model::kNumInputs] = {};
  x[2] = std::nan("");
  double ws[anfis_model::kWorkspaceSize];
  double y = 42.0;
  EXPECT_EQ(anfis_model::Evaluate(x, ws, &y), SugenoStatus::kNonFiniteInput);
  EXPECT_EQ(y, 42.0);
  float xf[gen_static_float::kNumInputs] = {1.0f, HUGE_VALF};
  float yf = 7.0f;
  EXPECT_EQ(gen_static_float::Evaluate(xf, &yf), SugenoStatus::kNonFiniteInput);
  EXPECT_EQ(yf, 7.0f);
}

// The tables the firmware compiled are the model's numbers: the double build bit for bit, the
// float build the nearest floats; both on the fast path (all MFs Gaussian) with valid tables.
TEST(GeneratedModel, TablesAreTheModelsNumbers) {
  const AnfisModel m = LoadModel(kX23);
  const runtime::SugenoView<double> v = m.View();
  ASSERT_EQ(anfis_model::kNumInputs, m.num_inputs());
  ASSERT_EQ(anfis_model::kNumRules, m.num_rules());
  ASSERT_EQ(anfis_model::kNumMfs, m.num_mfs());
  EXPECT_EQ(anfis_model::kModel.partition, runtime::Partition::kScatter);
  EXPECT_EQ(std::memcmp(anfis_model::kMfParams, v.mf_params, sizeof anfis_model::kMfParams), 0);
  EXPECT_EQ(std::memcmp(anfis_model::kConsequents, v.consequents, sizeof anfis_model::kConsequents),
            0);
  EXPECT_EQ(std::memcmp(anfis_model::kScales, v.input_scales, sizeof anfis_model::kScales), 0);
  for (std::size_t k = 0; k < m.num_mfs() * runtime::kMembershipParamStride; ++k) {
    EXPECT_EQ(gen_x23_float::kMfParams[k], static_cast<float>(v.mf_params[k])) << k;
  }
  for (std::size_t i = 0; i < m.num_inputs(); ++i) {
    EXPECT_EQ(anfis_model::kInvScales[i], 1.0 / m.scale(i)) << i;
  }
  EXPECT_TRUE(anfis_model::kFastPath && gen_x23_float::kFastPath && gen_static::kFastPath &&
              gen_static_float::kFastPath);
  EXPECT_TRUE(anfis_model::TablesAreValid());
  EXPECT_TRUE(gen_x23_float::TablesAreValid());
  EXPECT_TRUE(gen_static::TablesAreValid());
  EXPECT_TRUE(gen_static_float::TablesAreValid());
  EXPECT_EQ(gen_static::kModel.partition, runtime::Partition::kGrid);
  EXPECT_EQ(gen_static::kMfCounts[0], LoadModel(kStatic).mf_count(0));
}

// What was compiled is what EmitModel writes for the same options (the build ran the CLI).
TEST(GeneratedModel, CompiledHeadersAreTheEmittersText) {
  struct Case {
    const char* model;
    const char* dir;
    const char* file;
    codegen::Scalar scalar;
    const char* name_space;
  };
  const Case cases[] = {
      {kX23, ANFIS_GENERATED_X23_DIR, "x23_", codegen::Scalar::kDouble, "anfis_model"},
      {kX23, ANFIS_GENERATED_X23_FLOAT_DIR, "x23_float_", codegen::Scalar::kFloat, "gen_x23_float"},
      {kStatic, ANFIS_GENERATED_STATIC_DIR, "static_", codegen::Scalar::kDouble, "gen_static"},
      {kStatic, ANFIS_GENERATED_STATIC_FLOAT_DIR, "static_float_", codegen::Scalar::kFloat,
       "gen_static_float"}};
  for (const Case& c : cases) {
    codegen::EmitOptions options;
    options.scalar = c.scalar;
    options.name_space = c.name_space;
    options.file_prefix = c.file;
    const codegen::EmitSummary sum = codegen::EmitModel(LoadModel(c.model), options);
    ASSERT_EQ(sum.files.size(), 1u);
    EXPECT_EQ(sum.files[0].name, std::string(c.file) + "model.h");
    EXPECT_EQ(ReadFile(std::string(c.dir) + "/" + sum.files[0].name), sum.files[0].contents)
        << c.file;
  }
}

#define ANFIS_MODEL_BYTES(ns)                                                                  \
  (sizeof(ns::kMfKinds) + sizeof(ns::kMfParams) + sizeof(ns::kOffsets) + sizeof(ns::kScales) + \
   sizeof(ns::kConsequents) + sizeof(ns::kModel) + sizeof(ns::kInvScales) +                    \
   sizeof(ns::kInvWidths) + sizeof(ns::kReciprocals))

TEST(GeneratedModel, FootprintIsWhatTheEmitterReports) {
  codegen::EmitOptions options;
  const AnfisModel x23 = LoadModel(kX23), st = LoadModel(kStatic);
  EXPECT_EQ(codegen::EmitModel(x23, options).table_bytes, ANFIS_MODEL_BYTES(anfis_model));
  EXPECT_EQ(codegen::EmitModel(st, options).table_bytes,
            ANFIS_MODEL_BYTES(gen_static) + sizeof(gen_static::kMfCounts));
  options.scalar = codegen::Scalar::kFloat;
  EXPECT_EQ(codegen::EmitModel(x23, options).table_bytes, ANFIS_MODEL_BYTES(gen_x23_float));
  EXPECT_EQ(codegen::EmitModel(st, options).table_bytes,
            ANFIS_MODEL_BYTES(gen_static_float) + sizeof(gen_static_float::kMfCounts));
  std::printf("x23 tables: double %zu B, float %zu B\n", ANFIS_MODEL_BYTES(anfis_model),
              ANFIS_MODEL_BYTES(gen_x23_float));
}

}  // namespace
}  // namespace anfis
