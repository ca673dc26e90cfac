#include "sca/workload.hpp"

#include <algorithm>
#include <cmath>

namespace sca {
namespace {

// splitmix64: a tiny, portable generator, so that the workload is the same with every
// standard library (std::uniform_real_distribution is not specified bit-exactly).
double nextUniform(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;  // [0, 1)
}

void limits(const Joint& j, double& lo, double& hi) {
  const double span = j.type == JointType::kRevolute ? M_PI : 1.0;
  lo = std::isfinite(j.lower) ? j.lower : -span;
  hi = std::isfinite(j.upper) ? j.upper : span;
}

}  // namespace

Eigen::VectorXd uniformConfiguration(const Model& model, std::uint64_t& state) {
  Eigen::VectorXd q(model.dof());
  for (std::int32_t i = 0; i < model.dof(); ++i) {
    double lo, hi;
    limits(model.kinematics.joints[model.kinematics.joint_of_dof[i]], lo, hi);
    q[i] = lo + (hi - lo) * nextUniform(state);
  }
  return q;
}

std::vector<Eigen::VectorXd> standardWorkload(const Model& model, const WorkloadOptions& options) {
  std::uint64_t state = options.seed;
  const auto n_entangled = static_cast<std::size_t>(std::lround(options.entangled_share * options.count));
  const NamedConfiguration* home = model.findConfiguration("home");
  const NamedConfiguration* crossed = model.findConfiguration("arms_crossed");
  const Eigen::VectorXd start = home ? home->q : Eigen::VectorXd::Zero(model.dof());
  const Eigen::VectorXd target = crossed ? crossed->q : uniformConfiguration(model, state);

  std::vector<Eigen::VectorXd> out;
  out.reserve(options.count);
  for (std::size_t k = 0; k < n_entangled; ++k) {
    // s in [0, 1.1]: from home to a little past arms_crossed, where the arms entangle most.
    const double s = n_entangled > 1 ? 1.1 * static_cast<double>(k) / static_cast<double>(n_entangled - 1) : 1.0;
    Eigen::VectorXd q = start + s * (target - start);
    for (std::int32_t i = 0; i < model.dof(); ++i) {
      double lo, hi;
      limits(model.kinematics.joints[model.kinematics.joint_of_dof[i]], lo, hi);
      q[i] = std::clamp(q[i] + 0.05 * (2.0 * nextUniform(state) - 1.0), lo, hi);
    }
    out.push_back(q);
  }
  while (out.size() < options.count) out.push_back(uniformConfiguration(model, state));
  return out;
}

}  // namespace sca
