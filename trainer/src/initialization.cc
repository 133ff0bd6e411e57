#include "anfis/trainer/initialization.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "anfis/core/util/error.h"
#include "parallel.h"

namespace anfis::trainer {
namespace {

using runtime::MembershipKind;

std::vector<ModelInput> InputsOf(const Dataset& data) {
  std::vector<ModelInput> inputs;
  for (const std::string& name : data.input_names) inputs.push_back(ModelInput{name, "", 0});
  return inputs;
}

// Offsets and scales from the data range; a constant column is an error.
void ScaleToRange(const Dataset& data, const std::string& where, AnfisModel* model) {
  const DataRange range = ComputeRange(data);
  for (size_t i = 0; i < data.num_inputs(); ++i) {
    const Eigen::Index ii = static_cast<Eigen::Index>(i);
    const double span = range.max(ii) - range.min(ii);
    if (!(span > 0.0)) {
      throw Error(where, "input '" + data.input_names[i] +
                             "' is constant (zero variance): it cannot be scaled or partitioned");
    }
    model->set_scaling(i, range.min(ii), span);
  }
}

// The per-input premise mask of the options: all true when empty; at least one input kept.
std::vector<bool> PremiseMask(const std::vector<bool>& in_premise, size_t n,
                              const std::string& where) {
  if (in_premise.empty()) return std::vector<bool>(n, true);
  if (in_premise.size() != n) {
    throw Error(where, "in_premise has " + std::to_string(in_premise.size()) + " entries for " +
                           std::to_string(n) + " inputs");
  }
  if (std::none_of(in_premise.begin(), in_premise.end(), [](bool b) { return b; })) {
    throw Error(where, "every input is outside the premises; at least one must define the rules");
  }
  return in_premise;
}

void FinishModel(const Dataset& data, const LeastSquaresOptions& ls, AnfisModel* model) {
  model->set_name(data.output_name.empty() ? "anfis" : data.output_name);
  model->set_output(data.output_name);
  model->set_kind(ModelKind::kStatic);
  FitConsequents(data, ls, model);
}

}  // namespace

MembershipFunction OutsidePremiseMf() { return MembershipFunction::Gaussian(0.5, 1000.0); }

bool GridOptions::IsValid(std::string* error) const {
  std::string e;
  if (mfs_per_input.empty()) e = "mfs_per_input is empty";
  for (size_t m : mfs_per_input) {
    if (m == 0) e = "every input needs at least one MF";
  }
  if (mf_kind != MembershipKind::kGaussian && mf_kind != MembershipKind::kGeneralizedBell) {
    e = "unknown MF kind";
  }
  std::string ls;
  if (e.empty() && !least_squares.IsValid(&ls)) e = "least_squares: " + ls;
  if (error != nullptr) *error = e;
  return e.empty();
}

bool SubclustOptions::IsValid(std::string* error) const {
  std::string e;
  if (radii.empty()) e = "radii is empty";
  for (double r : radii) {
    if (!(r > 0.0 && r <= 1.0)) e = "every radius must be in (0, 1]";
  }
  if (!(squash_factor > 0.0)) e = "squash_factor must be > 0";
  if (!(accept_ratio > 0.0 && accept_ratio <= 1.0)) e = "accept_ratio must be in (0, 1]";
  if (!(reject_ratio >= 0.0 && reject_ratio <= accept_ratio)) {
    e = "reject_ratio must be in [0, accept_ratio]";
  }
  if (num_threads < 1) e = "num_threads must be >= 1";
  if (error != nullptr) *error = e;
  return e.empty();
}

bool ScatterOptions::IsValid(std::string* error) const {
  std::string e;
  std::string sub;
  if (!subclust.IsValid(&sub)) e = "subclust: " + sub;
  std::string ls;
  if (e.empty() && !least_squares.IsValid(&ls)) e = "least_squares: " + ls;
  if (error != nullptr) *error = e;
  return e.empty();
}

AnfisModel InitGrid(const Dataset& data, const GridOptions& options) {
  const std::string where = "grid initialisation";
  std::string error;
  if (!options.IsValid(&error)) throw Error(where, "invalid options: " + error);
  data.Validate(where);
  const size_t n = data.num_inputs();
  if (options.mfs_per_input.size() != 1 && options.mfs_per_input.size() != n) {
    throw Error(where, "mfs_per_input has " + std::to_string(options.mfs_per_input.size()) +
                           " entries for " + std::to_string(n) + " inputs (expected 1 or " +
                           std::to_string(n) + ")");
  }
  std::vector<size_t> counts(n);
  for (size_t i = 0; i < n; ++i) {
    counts[i] =
        options.mfs_per_input.size() == 1 ? options.mfs_per_input[0] : options.mfs_per_input[i];
  }
  const std::vector<bool> in_premise = PremiseMask(options.in_premise, n, where);
  for (size_t i = 0; i < n; ++i) {
    if (!in_premise[i]) counts[i] = 1;
  }
  std::vector<ModelInput> inputs = InputsOf(data);
  for (size_t i = 0; i < n; ++i) inputs[i].premise = in_premise[i];
  AnfisModel model = AnfisModel::Grid(std::move(inputs), counts);
  ScaleToRange(data, where, &model);
  const double kHalfWidthToSigma = 1.0 / std::sqrt(2.0 * std::log(2.0));
  for (size_t i = 0; i < n; ++i) {
    const size_t m = counts[i];
    if (!in_premise[i]) {
      model.set_mf(i, 0, OutsidePremiseMf());
      continue;
    }
    // A single MF covers the whole range, crossing 0.5 at its ends.
    const double half_spacing = m == 1 ? 0.5 : 0.5 / static_cast<double>(m - 1);
    for (size_t j = 0; j < m; ++j) {
      const double c = m == 1 ? 0.5 : static_cast<double>(j) / static_cast<double>(m - 1);
      model.set_mf(i, j,
                   options.mf_kind == MembershipKind::kGaussian
                       ? MembershipFunction::Gaussian(c, half_spacing * kHalfWidthToSigma)
                       : MembershipFunction::Bell(half_spacing, 2.0, c));
    }
  }
  FinishModel(data, options.least_squares, &model);
  return model;
}

SubclustResult Subclust(const Eigen::MatrixXd& points, const SubclustOptions& options) {
  const std::string where = "subtractive clustering";
  std::string error;
  if (!options.IsValid(&error)) throw Error(where, "invalid options: " + error);
  const Eigen::Index n = points.rows();
  const Eigen::Index dims = points.cols();
  if (n == 0 || dims == 0) throw Error(where, "no data");
  if (!points.allFinite()) throw Error(where, "the data contain a non-finite value");
  if (options.radii.size() != 1 && options.radii.size() != static_cast<size_t>(dims)) {
    throw Error(where, "radii has " + std::to_string(options.radii.size()) + " entries for " +
                           std::to_string(dims) + " dimensions (expected 1 or " +
                           std::to_string(dims) + ")");
  }
  SubclustResult result;
  result.min = points.colwise().minCoeff().transpose();
  result.max = points.colwise().maxCoeff().transpose();
  Eigen::VectorXd radius(dims);
  for (Eigen::Index d = 0; d < dims; ++d) {
    radius(d) =
        options.radii.size() == 1 ? options.radii[0] : options.radii[static_cast<size_t>(d)];
    if (!(result.max(d) > result.min(d))) {
      throw Error(where, "column " + std::to_string(d + 1) + " is constant (zero variance)");
    }
  }
  // Normalised to [0, 1] and divided by the radius, so distances are in units of r_a.
  Eigen::MatrixXd u(n, dims);
  for (Eigen::Index d = 0; d < dims; ++d) {
    u.col(d) =
        ((points.col(d).array() - result.min(d)) / (result.max(d) - result.min(d))) / radius(d);
  }
  const Eigen::MatrixXd ut = u.transpose();  // column per point: contiguous distance loops

  // Potentials P_i = sum_j exp(-4 ||u_i - u_j||^2), each by one thread in a fixed j order.
  Eigen::VectorXd potential(n);
  constexpr size_t kRowsPerChunk = 256;
  const RowBlocks blocks{static_cast<size_t>(n), kRowsPerChunk};
  internal::ParallelFor(blocks.num_blocks(), options.num_threads, [&](size_t b) {
    for (size_t i = blocks.begin(b), end = i + blocks.size(b); i < end; ++i) {
      const Eigen::Index ii = static_cast<Eigen::Index>(i);
      double sum = 0.0;
      for (Eigen::Index j = 0; j < n; ++j)
        sum += std::exp(-4.0 * (ut.col(ii) - ut.col(j)).squaredNorm());
      potential(ii) = sum;
    }
  });

  const double squash2 = options.squash_factor * options.squash_factor;
  std::vector<Eigen::Index> centres;
  std::vector<double> centre_potentials;
  double first_potential = 0.0;
  while (true) {
    Eigen::Index k = 0;
    const double p = potential.maxCoeff(&k);  // first index of the maximum: deterministic
    if (centres.empty()) {
      first_potential = p;
    } else if (!(p > options.accept_ratio * first_potential)) {
      if (p < options.reject_ratio * first_potential || !(p > 0.0)) break;
      double d_min = std::numeric_limits<double>::infinity();
      for (Eigen::Index c : centres) d_min = std::min(d_min, (ut.col(k) - ut.col(c)).norm());
      if (d_min + p / first_potential < 1.0) {
        potential(k) = 0.0;  // refused: try the next highest potential
        continue;
      }
    }
    centres.push_back(k);
    centre_potentials.push_back(p);
    // Subtract the accepted centre's influence, radius r_b = squash r_a.
    for (Eigen::Index i = 0; i < n; ++i) {
      potential(i) -= p * std::exp(-4.0 * (ut.col(i) - ut.col(k)).squaredNorm() / squash2);
    }
    if (static_cast<Eigen::Index>(centres.size()) == n) break;
  }

  result.centres.resize(static_cast<Eigen::Index>(centres.size()), dims);
  result.potentials.resize(static_cast<Eigen::Index>(centres.size()));
  for (size_t c = 0; c < centres.size(); ++c) {
    const Eigen::Index ci = static_cast<Eigen::Index>(c);
    result.centres.row(ci) = points.row(centres[c]);
    result.potentials(ci) = centre_potentials[c];
  }
  result.sigmas = (radius.array() * (result.max - result.min).array() / std::sqrt(8.0)).matrix();
  return result;
}

AnfisModel InitScatter(const Dataset& data, const ScatterOptions& options) {
  const std::string where = "subtractive clustering initialisation";
  std::string error;
  if (!options.IsValid(&error)) throw Error(where, "invalid options: " + error);
  data.Validate(where);
  const size_t n = data.num_inputs();
  const size_t dims = n + (options.cluster_output ? 1 : 0);
  SubclustOptions sub = options.subclust;
  if (sub.radii.size() == n && options.cluster_output) sub.radii.push_back(sub.radii.back());
  if (sub.radii.size() != 1 && sub.radii.size() != dims) {
    throw Error(where, "radii has " + std::to_string(options.subclust.radii.size()) +
                           " entries for " + std::to_string(n) + " inputs");
  }
  const std::vector<bool> in_premise = PremiseMask(options.in_premise, n, where);
  // The clustered dimensions: the premise inputs, then y; column[d] is the input of dimension d.
  std::vector<size_t> column;
  for (size_t i = 0; i < n; ++i) {
    if (in_premise[i]) column.push_back(i);
  }
  const Eigen::Index kept = static_cast<Eigen::Index>(column.size());
  if (sub.radii.size() != 1) {
    std::vector<double> radii;
    for (size_t i : column) radii.push_back(sub.radii[i]);
    if (options.cluster_output) radii.push_back(sub.radii.back());
    sub.radii = std::move(radii);
  }
  Eigen::MatrixXd points(data.x.rows(), kept + (options.cluster_output ? 1 : 0));
  for (Eigen::Index d = 0; d < kept; ++d) {
    points.col(d) = data.x.col(static_cast<Eigen::Index>(column[static_cast<size_t>(d)]));
  }
  if (options.cluster_output) {
    if (!(data.y.maxCoeff() > data.y.minCoeff())) {
      throw Error(where, "output '" + data.output_name + "' is constant (zero variance)");
    }
    points.col(kept) = data.y;
  }
  AnfisModel probe = AnfisModel::Grid(InputsOf(data), std::vector<size_t>(n, 1));
  ScaleToRange(data, where, &probe);  // names a constant input before clustering does
  const SubclustResult clusters = Subclust(points, sub);
  std::vector<ModelInput> inputs = InputsOf(data);
  for (size_t i = 0; i < n; ++i) inputs[i].premise = in_premise[i];
  AnfisModel model =
      AnfisModel::Scatter(std::move(inputs), static_cast<size_t>(clusters.centres.rows()));
  for (size_t i = 0; i < n; ++i) model.set_scaling(i, probe.offset(i), probe.scale(i));
  for (size_t i = 0; i < n; ++i) {
    if (in_premise[i]) continue;
    for (size_t r = 0; r < model.num_rules(); ++r) model.set_mf(i, r, OutsidePremiseMf());
  }
  for (Eigen::Index d = 0; d < kept; ++d) {
    const size_t i = column[static_cast<size_t>(d)];
    const double sigma_z = clusters.sigmas(d) / probe.scale(i);
    for (size_t r = 0; r < model.num_rules(); ++r) {
      const double c_z =
          (clusters.centres(static_cast<Eigen::Index>(r), d) - probe.offset(i)) / probe.scale(i);
      model.set_mf(i, r, MembershipFunction::Gaussian(c_z, sigma_z));
    }
  }
  FinishModel(data, options.least_squares, &model);
  return model;
}

}  // namespace anfis::trainer
