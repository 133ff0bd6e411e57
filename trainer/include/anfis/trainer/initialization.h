// Initial ANFIS structures from data, as MATLAB's genfis1 (grid partition) and genfis2 /
// subclust (subtractive clustering, Chiu 1994) build them, followed by a first least-squares fit
// of the consequents (least_squares.h).
//
// Input scaling is part of the model, not a hidden step: every input gets offset = its data
// minimum and scale = its data range (max - min), so the MFs live on z in [0, 1] over the data
// (runtime/sugeno.h). An input with zero range (a constant column) cannot be scaled and is an
// Error naming the column.
//
// Grid (genfis1): n_i MFs on input i with centres c_j = j / (n_i - 1) in z, and widths such that
// neighbours cross at membership 0.5 midway: Gaussian (eq. (11)) sigma = d / (2 sqrt(2 ln 2)),
// bell a = d / 2, b = 2, for the spacing d = 1 / (n_i - 1); a single MF sits at 0.5 and crosses
// 0.5 at the range ends. Rules = every combination (sugeno.h's grid order).
//
// Subtractive clustering (subclust): the points (inputs, plus the output unless disabled) are
// normalised to [0, 1] per dimension; every point gets the potential
//   P_i = sum_j exp(-4 ||(x_i - x_j) / r_a||^2)   (r_a: influence radius per dimension),
// the highest potential P_1 is the first centre, and after each accepted centre x* with potential
// P* every potential is reduced by P* exp(-4 ||(x_i - x*) / r_b||^2), r_b = squash r_a. The next
// candidate (highest remaining potential P) is accepted when P > accept P_1, ends the search when
// P < reject P_1, and otherwise is accepted only if d_min + P / P_1 >= 1, where d_min is its
// distance (in units of r_a) to the nearest centre; a refused candidate's potential is set to 0
// and the next one is tried. Each centre becomes a rule with Gaussian MFs at the centre's input
// coordinates and sigma_i = r_a,i range_i / sqrt(8) (sigma_i = r_a,i / sqrt(8) in z). Cost:
// O(N^2 d) time, O(N d) memory.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "anfis/core/model/anfis_model.h"
#include "anfis/runtime/membership.h"
#include "anfis/trainer/dataset.h"
#include "anfis/trainer/least_squares.h"

namespace anfis::trainer {

struct GridOptions {
  std::vector<size_t> mfs_per_input = {2};  // one count for every input, or one per input (>= 1)
  runtime::MembershipKind mf_kind = runtime::MembershipKind::kGaussian;  // Gaussian or gbell
  LeastSquaresOptions least_squares;                                     // the first consequent fit
  // Per input (empty: every input): false puts it outside the premises (ModelInput::premise):
  // one flat MF, kOutsidePremiseMf, instead of mfs_per_input.
  std::vector<bool> in_premise;

  bool IsValid(std::string* error) const;
};

// The MF of an input outside the premises: Gaussian(c = 0.5, sigma = 1000) in scaled units, the
// same in every rule, so flat to 1e-7 over the data range (and exactly cancelled by eq. (13)).
MembershipFunction OutsidePremiseMf();

struct SubclustOptions {
  std::vector<double> radii = {0.5};  // influence radius in (0, 1]: one for all dims, or per dim
  double squash_factor = 1.25;        // r_b = squash_factor * r_a (> 0)
  double accept_ratio = 0.5;          // accept a candidate when P > accept_ratio * P_1
  double reject_ratio = 0.15;         // stop when P < reject_ratio * P_1 (<= accept_ratio)
  int num_threads = 2;                // for the potentials; the result does not depend on it

  bool IsValid(std::string* error) const;
};

// Cluster centres in the original units of `points` (one row per centre, in the order found) and
// the potential each had when accepted.
struct SubclustResult {
  Eigen::MatrixXd centres;     // [num_clusters x dims]
  Eigen::VectorXd potentials;  // [num_clusters]
  Eigen::VectorXd sigmas;      // [dims]: r_a,i range_i / sqrt(8), original units
  Eigen::VectorXd min, max;    // the data bounds used for normalisation
};

// Subtractive clustering of the rows of `points` (dims = points.cols(); radii has 1 or dims
// entries). Throws Error for an empty set, non-finite values or a constant column.
SubclustResult Subclust(const Eigen::MatrixXd& points, const SubclustOptions& options);

struct ScatterOptions {
  SubclustOptions subclust;    // clustering parameters
  bool cluster_output = true;  // cluster [x y] jointly as genfis2 does (radii: 1, n or n + 1)
  LeastSquaresOptions least_squares;  // the first consequent fit
  // Per input (empty: every input): false puts it outside the premises (ModelInput::premise).
  // The clusters are found in the premise inputs (and y) only; radii per dimension, if given,
  // are still one per input (and y).
  std::vector<bool> in_premise;

  bool IsValid(std::string* error) const;
};

// genfis1: a grid-partition model over the data range, consequents fitted by least squares.
AnfisModel InitGrid(const Dataset& data, const GridOptions& options);

// genfis2: a scatter-partition model with one rule per cluster, consequents fitted by least
// squares.
AnfisModel InitScatter(const Dataset& data, const ScatterOptions& options);

}  // namespace anfis::trainer
