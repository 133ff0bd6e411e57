#include "anfis/core/model/model_json.h"

#include <utility>
#include <vector>

#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/json_cursor.h"

namespace anfis {

namespace {

using runtime::MembershipKind;
using runtime::Partition;

MembershipFunction ReadMembership(const JsonCursor& c) {
  c.RequireObject();
  const std::string type = c["type"].Choice({"gaussian", "gbell"});
  if (type == "gaussian") {
    c.RejectUnknownKeys({"type", "c", "sigma"});
    const double centre = c["c"].Number();
    return MembershipFunction::Gaussian(centre, c["sigma"].PositiveNumber());
  }
  c.RejectUnknownKeys({"type", "a", "b", "c"});
  const double a = c["a"].PositiveNumber();
  const double b = c["b"].PositiveNumber();
  return MembershipFunction::Bell(a, b, c["c"].Number());
}

std::string FormatIndices(const std::vector<size_t>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  return s + "]";
}

nlohmann::ordered_json MembershipJson(const MembershipFunction& mf) {
  nlohmann::ordered_json j;
  if (mf.kind == MembershipKind::kGaussian) {
    j["type"] = "gaussian";
    j["c"] = mf.centre;
    j["sigma"] = mf.width;
  } else {
    j["type"] = "gbell";
    j["a"] = mf.width;
    j["b"] = mf.shape;
    j["c"] = mf.centre;
  }
  return j;
}

}  // namespace

AnfisModel ParseModelJson(const std::string& text, const std::string& source) {
  const JsonCursor root = JsonCursor::Parse(text, source);
  root.RequireObject();
  const JsonCursor schema = root["schema"];
  if (schema.String() != kModelSchema) {
    schema.Fail("unsupported schema \"" + schema.String() + "\" (this tool reads \"" +
                kModelSchema + "\")");
  }
  const bool observer = root["kind"].Choice({"static", "observer"}) == "observer";
  if (observer) {
    root.RejectUnknownKeys({"schema", "name", "kind", "output", "sample_time_s", "partition",
                            "inputs", "rules", "provenance"});
  } else {
    root.RejectUnknownKeys(
        {"schema", "name", "kind", "output", "partition", "inputs", "rules", "provenance"});
  }
  const std::string name = root["name"].String();
  const std::string output = root["output"].String();
  const double sample_time_s = observer ? root["sample_time_s"].PositiveNumber() : 0.0;
  const Partition partition = root["partition"].Choice({"grid", "scatter"}) == "grid"
                                  ? Partition::kGrid
                                  : Partition::kScatter;
  const bool grid = partition == Partition::kGrid;

  // Inputs, and for a grid their MFs.
  const JsonCursor inputs_json = root["inputs"];
  const size_t n = inputs_json.Size();
  if (n == 0 || n > runtime::kMaxSugenoInputs) {
    inputs_json.Fail("expected 1 to " + std::to_string(runtime::kMaxSugenoInputs) +
                     " inputs, found " + std::to_string(n));
  }
  std::vector<ModelInput> inputs(n);
  std::vector<double> offsets(n), scales(n);
  std::vector<std::vector<MembershipFunction>> grid_mfs(n);
  for (size_t i = 0; i < n; ++i) {
    const JsonCursor in = inputs_json[i];
    if (observer && grid) {
      in.RejectUnknownKeys({"name", "signal", "lag", "offset", "scale", "premise", "mfs"});
    } else if (observer) {
      in.RejectUnknownKeys({"name", "signal", "lag", "offset", "scale", "premise"});
    } else if (grid) {
      in.RejectUnknownKeys({"name", "offset", "scale", "premise", "mfs"});
    } else {
      in.RejectUnknownKeys({"name", "offset", "scale", "premise"});
    }
    inputs[i].name = in["name"].String();
    if (in.Has("premise")) inputs[i].premise = in["premise"].Bool();
    if (observer) {
      inputs[i].signal = in["signal"].String();
      inputs[i].lag = static_cast<int>(in["lag"].IntegerInRange(0, kMaxObserverLag));
    }
    offsets[i] = in["offset"].Number();
    scales[i] = in["scale"].PositiveNumber();
    if (grid) {
      const JsonCursor mfs = in["mfs"];
      const size_t m = mfs.Size();
      if (m == 0) mfs.Fail("an input needs at least one MF");
      for (size_t j = 0; j < m; ++j) grid_mfs[i].push_back(ReadMembership(mfs[j]));
    }
  }

  // Rules.
  const JsonCursor rules_json = root["rules"];
  const size_t num_rules = rules_json.Size();
  AnfisModel model;
  if (grid) {
    std::vector<size_t> counts(n);
    for (size_t i = 0; i < n; ++i) counts[i] = grid_mfs[i].size();
    const size_t expected = runtime::GridNumRules(counts.data(), n);
    if (expected == 0) inputs_json.Fail("the grid of MFs is too large");
    if (num_rules != expected) {
      rules_json.Fail("a grid with MFs per input " + FormatIndices(counts) + " has " +
                      std::to_string(expected) + " rules, found " + std::to_string(num_rules));
    }
    model = AnfisModel::Grid(inputs, counts);
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = 0; j < counts[i]; ++j) model.set_mf(i, j, grid_mfs[i][j]);
    }
  } else {
    if (num_rules == 0) rules_json.Fail("a model needs at least one rule");
    model = AnfisModel::Scatter(inputs, num_rules);
  }
  for (size_t r = 0; r < num_rules; ++r) {
    const JsonCursor rule = rules_json[r];
    if (grid) {
      rule.RejectUnknownKeys({"mf_indices", "coefficients", "constant"});
      const JsonCursor indices = rule["mf_indices"];
      if (indices.Size() != n) {
        indices.Fail("expected " + std::to_string(n) + " MF indices (one per input), found " +
                     std::to_string(indices.Size()));
      }
      std::vector<size_t> found(n), wanted(n);
      for (size_t i = 0; i < n; ++i) {
        const long long last = static_cast<long long>(model.mf_count(i)) - 1;
        found[i] = static_cast<size_t>(indices[i].IntegerInRange(0, last));
        wanted[i] = model.RuleMf(r, i);
      }
      if (found != wanted) {
        indices.Fail("grid rule " + std::to_string(r) + " must use MFs " + FormatIndices(wanted) +
                     " (rules enumerate the grid with the last input fastest), found " +
                     FormatIndices(found));
      }
    } else {
      rule.RejectUnknownKeys({"mfs", "coefficients", "constant"});
      const JsonCursor mfs = rule["mfs"];
      if (mfs.Size() != n) {
        mfs.Fail("expected " + std::to_string(n) + " MFs (one per input), found " +
                 std::to_string(mfs.Size()));
      }
      for (size_t i = 0; i < n; ++i) model.set_mf(i, r, ReadMembership(mfs[i]));
    }
    const std::vector<double> coefficients = rule["coefficients"].NumberArray(n);
    model.set_consequent(r, coefficients, rule["constant"].Number());
  }

  for (size_t i = 0; i < n; ++i) model.set_scaling(i, offsets[i], scales[i]);
  model.set_name(name);
  model.set_kind(observer ? ModelKind::kObserver : ModelKind::kStatic);
  model.set_output(output);
  model.set_sample_time_s(sample_time_s);
  if (root.Has("provenance")) {
    const JsonCursor provenance = root["provenance"];
    provenance.RequireObject();
    model.mutable_provenance() = provenance.raw();
  }
  // What the cursor cannot see field by field: names, uniqueness, lags of recurrent inputs.
  if (const auto problem = model.FindProblem()) {
    throw Error(source + ": " + (problem->path.empty() ? "(root)" : problem->path), problem->what);
  }
  return model;
}

AnfisModel LoadModel(const std::string& path) { return ParseModelJson(ReadFile(path), path); }

std::string ModelToJson(const AnfisModel& model) {
  model.Validate();
  const bool observer = model.kind() == ModelKind::kObserver;
  const bool grid = model.partition() == Partition::kGrid;
  const size_t n = model.num_inputs();
  nlohmann::ordered_json j;
  j["schema"] = kModelSchema;
  j["name"] = model.name();
  j["kind"] = observer ? "observer" : "static";
  j["output"] = model.output();
  if (observer) j["sample_time_s"] = model.sample_time_s();
  j["partition"] = grid ? "grid" : "scatter";
  nlohmann::ordered_json inputs = nlohmann::ordered_json::array();
  for (size_t i = 0; i < n; ++i) {
    const ModelInput& in = model.inputs()[i];
    nlohmann::ordered_json ij;
    ij["name"] = in.name;
    if (observer) {
      ij["signal"] = in.signal;
      ij["lag"] = in.lag;
    }
    ij["offset"] = model.offset(i);
    ij["scale"] = model.scale(i);
    if (!in.premise) ij["premise"] = false;  // written only when off: older files are unchanged
    if (grid) {
      nlohmann::ordered_json mfs = nlohmann::ordered_json::array();
      for (size_t m = 0; m < model.mf_count(i); ++m) mfs.push_back(MembershipJson(model.mf(i, m)));
      ij["mfs"] = std::move(mfs);
    }
    inputs.push_back(std::move(ij));
  }
  j["inputs"] = std::move(inputs);
  nlohmann::ordered_json rules = nlohmann::ordered_json::array();
  for (size_t r = 0; r < model.num_rules(); ++r) {
    nlohmann::ordered_json rj;
    if (grid) {
      nlohmann::ordered_json indices = nlohmann::ordered_json::array();
      for (size_t i = 0; i < n; ++i) indices.push_back(model.RuleMf(r, i));
      rj["mf_indices"] = std::move(indices);
    } else {
      nlohmann::ordered_json mfs = nlohmann::ordered_json::array();
      for (size_t i = 0; i < n; ++i) mfs.push_back(MembershipJson(model.mf(i, r)));
      rj["mfs"] = std::move(mfs);
    }
    nlohmann::ordered_json coefficients = nlohmann::ordered_json::array();
    for (size_t i = 0; i < n; ++i) coefficients.push_back(model.coefficient(r, i));
    rj["coefficients"] = std::move(coefficients);
    rj["constant"] = model.constant(r);
    rules.push_back(std::move(rj));
  }
  j["rules"] = std::move(rules);
  // nlohmann::json keeps object keys sorted, so free-form provenance is written in key order
  // whatever order its author used: stable across load and save.
  j["provenance"] = nlohmann::ordered_json(model.provenance());
  return DumpJson(j);
}

void SaveModel(const AnfisModel& model, const std::string& path) {
  std::string text;
  try {
    text = ModelToJson(model);
  } catch (const Error& e) {
    throw Error(path + ": " + (e.where().empty() ? "(root)" : e.where()), e.what_only());
  }
  WriteFileAtomically(path, text);
}

}  // namespace anfis
