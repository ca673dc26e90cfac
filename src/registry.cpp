// The make*Backend factories of the public headers, over the self-registering registries.
#include "src/registry.hpp"

#include <stdexcept>

namespace sca {
namespace {

template <class Registry>
std::vector<BackendInfo> listOf() {
  std::vector<BackendInfo> out;
  for (const auto& e : Registry::entries()) out.push_back(e.info);
  return out;
}

template <class Registry>
const typename Registry::Entry& find(std::string_view kind, std::string_view name) {
  for (const auto& e : Registry::entries())
    if (e.info.name == name) return e;
  std::string known;
  for (const auto& e : Registry::entries()) known += (known.empty() ? "" : ", ") + e.info.name;
  throw std::invalid_argument("unknown " + std::string(kind) + " '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace

std::unique_ptr<DistanceBackend> makeDistanceBackend(std::string_view name, const Model& model) {
  return find<detail::DistanceRegistry>("distance backend", name).make(model);
}
std::vector<BackendInfo> distanceBackends() { return listOf<detail::DistanceRegistry>(); }

std::unique_ptr<DynamicsBackend> makeDynamicsBackend(std::string_view name, const Model& model) {
  return find<detail::DynamicsRegistry>("dynamics backend", name).make(model);
}
std::vector<BackendInfo> dynamicsBackends() { return listOf<detail::DynamicsRegistry>(); }

PipelineOptions resolveOptions(const PipelineOptions& options) {
  PipelineOptions resolved = options;
  // An implementation's own backend: the one of its name, else of its name up to the first '-'
  // (a variant such as "optimized-2core" uses the "optimized" backends).
  const std::string family = options.implementation.substr(0, options.implementation.find('-'));
  auto own = [&](const std::vector<BackendInfo>& known) {
    for (const auto& b : known)
      if (b.name == options.implementation) return options.implementation;
    for (const auto& b : known)
      if (b.name == family) return family;
    return std::string("reference");
  };
  if (resolved.distance_backend.empty()) resolved.distance_backend = own(distanceBackends());
  if (resolved.dynamics_backend.empty()) resolved.dynamics_backend = own(dynamicsBackends());
  return resolved;
}

std::unique_ptr<Pipeline> makePipeline(const Model& model, const PipelineOptions& options) {
  const PipelineOptions resolved = resolveOptions(options);
  return find<detail::PipelineRegistry>("pipeline implementation", resolved.implementation).make(model, resolved);
}
std::vector<BackendInfo> pipelineImplementations() { return listOf<detail::PipelineRegistry>(); }

std::string_view toString(DistanceStatus s) {
  switch (s) {
    case DistanceStatus::kSeparated: return "separated";
    case DistanceStatus::kPenetrating: return "penetrating";
    case DistanceStatus::kNotConverged: return "not_converged";
    case DistanceStatus::kCulled: return "culled";
  }
  return "unknown";
}

std::string_view toString(CycleMode m) {
  switch (m) {
    case CycleMode::kNormal: return "normal";
    case CycleMode::kMaxForce: return "max_force";
    case CycleMode::kBrakesEngaged: return "brakes_engaged";
  }
  return "unknown";
}

std::string_view toString(StopReason r) {
  switch (r) {
    case StopReason::kNone: return "none";
    case StopReason::kGeometricDistance: return "geometric_distance";
    case StopReason::kOvershootDistance: return "overshoot_distance";
    case StopReason::kNonFiniteInput: return "non_finite_input";
    case StopReason::kSizeMismatch: return "size_mismatch";
    case StopReason::kNumericalFailure: return "numerical_failure";
    case StopReason::kLatched: return "latched";
  }
  return "unknown";
}

std::string_view toString(PairAction a) {
  switch (a) {
    case PairAction::kOutside: return "outside";
    case PairAction::kField: return "field";
    case PairAction::kMaxForce: return "max_force";
    case PairAction::kBrakeOvershoot: return "brake_overshoot";
    case PairAction::kBrakeGeometric: return "brake_geometric";
  }
  return "unknown";
}

}  // namespace sca
