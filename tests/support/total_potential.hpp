#pragma once
// E_rep,tot (11), computed independently of the pipelines, and its central-difference gradient:
// the tests of (12), tau_coll = -dE_rep,tot/dq at q_dot = 0 (pipeline_reference_test with the
// exact sphere distances, pipeline_justin_test with the reference backend).

#include <algorithm>
#include <memory>
#include <numeric>
#include <set>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/formulas.hpp"
#include "sca/distance.hpp"
#include "sca/kinematics.hpp"
#include "sca/model.hpp"

namespace sca::test {

/// E_rep,tot (11) over the n_p closest pairs of the distance backend named `backend`;
/// `selected` is the closest-pair set of the last call, `all` its distances.
struct TotalPotential {
  const Model& model;
  std::string_view backend;
  std::unique_ptr<DistanceBackend> distance = makeDistanceBackend(backend, model);
  std::vector<Eigen::Isometry3d> X_WL = std::vector<Eigen::Isometry3d>(model.kinematics.links.size());
  std::vector<PairDistance> all = std::vector<PairDistance>(model.checked_pairs.size());
  std::set<std::size_t> selected{};

  double operator()(const Eigen::VectorXd& q) {
    computeLinkPoses(model, q, X_WL);
    distance->computeDistances(X_WL, all);
    std::vector<std::size_t> order(all.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return all[a].distance < all[b].distance; });
    order.resize(std::min<std::size_t>(order.size(), model.params.n_p));
    selected = std::set<std::size_t>(order.begin(), order.end());
    double E = 0.0;
    for (const std::size_t k : order) {
      const auto& pair = model.checked_pairs[k];
      const core::FieldParameters field{
          model.params.d_start, std::min(model.volumes[pair.a].F_max, model.volumes[pair.b].F_max)};
      E += core::repulsivePotential(all[k].distance, field);  // (14)
    }
    return E;
  }
};

/// dE/dq at q by central differences with step h; *switched tells whether the closest-pair set
/// at some q +- h e_i differs from the one at q (then E is not one smooth function there).
inline Eigen::VectorXd potentialGradient(TotalPotential& E, const Eigen::VectorXd& q, double h, bool* switched) {
  E(q);
  const std::set<std::size_t> at_q = E.selected;
  Eigen::VectorXd grad(q.size());
  *switched = false;
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    Eigen::VectorXd qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    const double Ep = E(qp);
    *switched |= E.selected != at_q;
    const double Em = E(qm);
    *switched |= E.selected != at_q;
    grad[i] = (Ep - Em) / (2 * h);
  }
  return grad;
}

}  // namespace sca::test
