// Test support shared by the exchange-format suites (tests/core/imex_*_test.cc): random static
// models, random inputs in a box, the rounding tolerance of folding the input scaling into the
// parameters (core/imex/static_model.h), and ExpectError (expect_error.h) for these suites.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "anfis/core/model/anfis_model.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/random.h"
#include "support/expect_error.h"

namespace anfis::imex::test {

using runtime::MembershipKind;

using anfis::test::ExpectError;  // expect_error.h

inline bool Contains(const std::vector<std::string>& lines, const std::string& word) {
  for (const std::string& l : lines) {
    if (l.find(word) != std::string::npos) return true;
  }
  return false;
}

// A random model: grid (1-3 inputs, 1-3 MFs each) or scatter (2-4 inputs, 2-6 rules: with one
// input or one rule a scatter partition is also a grid, and reads back as one), each MF a
// Gaussian or a bell, with or without input scaling.
inline AnfisModel RandomModel(Random& rng, bool grid, bool scaled, int index) {
  const size_t n = static_cast<size_t>(rng.UniformInt(grid ? 1 : 2, grid ? 3 : 4));
  std::vector<ModelInput> inputs;
  for (size_t i = 0; i < n; ++i) inputs.push_back({"x" + std::to_string(i), "", 0});
  std::vector<size_t> counts;
  for (size_t i = 0; i < n; ++i) counts.push_back(static_cast<size_t>(rng.UniformInt(1, 3)));
  AnfisModel m = grid ? AnfisModel::Grid(inputs, counts)
                      : AnfisModel::Scatter(inputs, static_cast<size_t>(rng.UniformInt(2, 6)));
  m.set_name((grid ? "random_grid_" : "random_scatter_") + std::to_string(index));
  m.set_output("y");
  for (size_t i = 0; i < n; ++i) {
    if (scaled) {
      // Scales across four decades, offsets within a few scales (a normalised signal).
      const double scale = std::pow(10.0, rng.Uniform(-2.0, 2.0));
      m.set_scaling(i, scale * rng.Uniform(-5.0, 5.0), scale);
    }
    for (size_t j = 0; j < m.mf_count(i); ++j) {
      const double c = rng.Uniform(-2.0, 2.0);
      const double w = rng.Uniform(0.3, 1.5);
      m.set_mf(i, j,
               rng.Uniform() < 0.5 ? MembershipFunction::Gaussian(c, w)
                                   : MembershipFunction::Bell(w, rng.Uniform(0.5, 3.0), c));
    }
  }
  for (size_t r = 0; r < m.num_rules(); ++r) {
    std::vector<double> p;
    for (size_t i = 0; i < n; ++i) p.push_back(rng.Normal());
    m.set_consequent(r, p, rng.Normal());
  }
  return m;
}

inline std::vector<double> RandomInput(Random& rng,
                                       const std::vector<std::pair<double, double>>& box) {
  std::vector<double> x;
  for (const auto& [lo, hi] : box) x.push_back(rng.Uniform(lo, hi));
  return x;
}

// How far the folded static copy of `m` (static_model.h) may be from `m` at x. `rel` |y| + 1e-15
// is the target; on top comes the first-order effect of rounding, which no double representation
// of the folded model avoids: the folded consequent p'_i x_i + q' sums terms of size
// |p_i| (|z_i| + |o_i / s_i|) (C below), and an error of k units in the last place of c' or
// sigma' moves log mu by |d log mu / d d| ((|z| + |c| + |o / s|) / sigma + |d|) k eps, which
// moves y by wbar_r |f_r - y| times that (F below, eqs. (13), (15)). Measured on these models the
// difference stays below 4 eps (C + F); the tolerance allows 16.
inline double FoldingTolerance(const AnfisModel& m, const std::vector<double>& x, double rel) {
  const std::vector<double> wbar = m.NormalizedFiringStrengths(x);
  const double y = m.Evaluate(x);
  double c_sum = 0.0, f_sum = 0.0;
  for (size_t r = 0; r < m.num_rules(); ++r) {
    double f = m.constant(r), terms = std::fabs(m.constant(r)), lambda = 0.0;
    for (size_t i = 0; i < m.num_inputs(); ++i) {
      const double z = (x[i] - m.offset(i)) / m.scale(i);
      const double shift = std::fabs(m.offset(i) / m.scale(i));
      f += m.coefficient(r, i) * z;
      terms += std::fabs(m.coefficient(r, i)) * (std::fabs(z) + shift);
      const MembershipFunction mf = m.mf(i, m.RuleMf(r, i));
      const double d = std::fabs((z - mf.centre) / mf.width);
      double slope = d;  // Gaussian: log mu = -d^2 / 2
      if (mf.kind == MembershipKind::kGeneralizedBell) {
        const double t = std::pow(d, 2.0 * mf.shape);  // log mu = -log(1 + t)
        slope = d == 0.0 ? 0.0 : 2.0 * mf.shape / d * (t / (1.0 + t));
      }
      lambda += slope * ((std::fabs(z) + std::fabs(mf.centre) + shift) / mf.width + d);
    }
    c_sum += wbar[r] * terms;
    f_sum += wbar[r] * std::fabs(f - y) * lambda;
  }
  return rel * std::fabs(y) + 1e-15 +
         16.0 * std::numeric_limits<double>::epsilon() * (c_sum + f_sum);
}

}  // namespace anfis::imex::test
