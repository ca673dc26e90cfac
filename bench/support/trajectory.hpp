#pragma once
// The workload's entangling motion as a smooth trajectory sampled every control period (for the
// latency and growth benchmarks, which run consecutive cycles rather than jumping between
// configurations): q(t) = start + s(t) (target - start), s(t) = 0.55 (1 - cos(2 pi t / T)), so
// the arms go from "home" to a little past "arms_crossed" (s = 1.1, as sca::standardWorkload)
// and back every T seconds; q_dot is its exact derivative. Models without those SRDF states use
// q = 0 and a seeded uniform target, as standardWorkload does.

#include <cmath>
#include <cstdint>

#include <Eigen/Core>

#include "sca/model.hpp"
#include "sca/workload.hpp"

namespace sca::bench {

class EntanglingTrajectory {
 public:
  static constexpr double kPeriod = 5.0;  ///< T [s], the default
  explicit EntanglingTrajectory(const Model& model, double period_s = kPeriod) : period_(period_s) {
    std::uint64_t state = 2011;
    const NamedConfiguration* home = model.findConfiguration("home");
    const NamedConfiguration* crossed = model.findConfiguration("arms_crossed");
    start_ = home ? home->q : Eigen::VectorXd::Zero(model.dof());
    delta_ = (crossed ? crossed->q : uniformConfiguration(model, state)) - start_;
  }
  /// q and q_dot at time t [s] (no allocation: the outputs are sized by the caller).
  void sample(double t, Eigen::VectorXd& q, Eigen::VectorXd& qd) const {
    const double w = 2.0 * M_PI / period_;
    q = start_ + (0.55 * (1.0 - std::cos(w * t))) * delta_;
    qd = (0.55 * w * std::sin(w * t)) * delta_;
  }

 private:
  double period_;
  Eigen::VectorXd start_, delta_;
};

}  // namespace sca::bench
