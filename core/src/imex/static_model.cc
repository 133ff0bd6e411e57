#include "anfis/core/imex/static_model.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"

namespace anfis::imex {

StaticModel ToStaticModel(const AnfisModel& model) {
  model.Validate();
  StaticModel out{model, {}};
  AnfisModel& m = out.model;
  const size_t n = model.num_inputs();
  bool scaled = false;
  for (size_t i = 0; i < n; ++i) {
    const double o = model.offset(i);
    const double s = model.scale(i);
    scaled = scaled || o != 0.0 || s != 1.0;
    for (size_t j = 0; j < model.mf_count(i); ++j) {
      MembershipFunction mf = model.mf(i, j);
      mf.centre = o + s * mf.centre;
      mf.width = s * mf.width;
      m.set_mf(i, j, mf);
    }
    m.set_scaling(i, 0.0, 1.0);
  }
  for (size_t r = 0; r < model.num_rules(); ++r) {
    std::vector<double> p(n);
    double q = model.constant(r);
    for (size_t i = 0; i < n; ++i) {
      p[i] = model.coefficient(r, i) / model.scale(i);
      q -= model.coefficient(r, i) * model.offset(i) / model.scale(i);
    }
    m.set_consequent(r, p, q);
  }
  if (scaled) {
    out.dropped.push_back(
        "input scaling: folded into the MF parameters and the consequents (same function, "
        "rounding differences only)");
  }
  if (model.kind() == ModelKind::kObserver) {
    std::string regressors;
    for (size_t i = 0; i < n; ++i) {
      const ModelInput& in = model.inputs()[i];
      regressors += (i ? ", " : "") + in.name;
      m.mutable_input(i).signal.clear();
      m.mutable_input(i).lag = 0;
    }
    out.dropped.push_back("observer structure: the inputs are the regressors " + regressors +
                          " (signal lags and the recurrent self input are not represented)");
    out.dropped.push_back("observer sample time " + FormatSignificant(model.sample_time_s(), 6) +
                          " s");
    m.set_kind(ModelKind::kStatic);
    m.set_sample_time_s(0.0);
  }
  if (!model.provenance().empty()) {
    out.dropped.push_back("training provenance");
    m.mutable_provenance() = nlohmann::json::object();
  }
  m.Validate();
  return out;
}

std::vector<std::pair<double, double>> InputRanges(const AnfisModel& static_model) {
  std::vector<std::pair<double, double>> ranges;
  for (size_t i = 0; i < static_model.num_inputs(); ++i) {
    double lo = 0, hi = 0;
    for (size_t j = 0; j < static_model.mf_count(i); ++j) {
      const MembershipFunction mf = static_model.mf(i, j);
      const double x = static_model.offset(i) + static_model.scale(i) * mf.centre;
      const double w = 3.0 * static_model.scale(i) * mf.width;
      lo = j == 0 ? x - w : std::min(lo, x - w);
      hi = j == 0 ? x + w : std::max(hi, x + w);
    }
    ranges.emplace_back(lo, hi);
  }
  return ranges;
}

std::vector<std::pair<double, double>> ExportRanges(const AnfisModel& static_model,
                                                    const ExportOptions& options) {
  if (options.input_ranges.empty()) return InputRanges(static_model);
  const size_t n = static_model.num_inputs();
  if (options.input_ranges.size() != n) {
    throw Error("input_ranges", std::to_string(options.input_ranges.size()) +
                                    " ranges given for a model with " + std::to_string(n) +
                                    " inputs");
  }
  for (size_t i = 0; i < n; ++i) {
    const auto [lo, hi] = options.input_ranges[i];
    if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo <= hi)) {
      throw Error("input_ranges/" + std::to_string(i), "the range of input \"" +
                                                           static_model.inputs()[i].name +
                                                           "\" must be finite with min <= max");
    }
  }
  return options.input_ranges;
}

}  // namespace anfis::imex
