// sca/dynamics.hpp stands alone: it declares the dynamics interface and its BackendInfo list
// without pulling in the distance interface. Compiles only if distance.hpp is not included
// (the names below would then be redefinitions) (layout_dynamics_header_needs_no_distance).
#include "sca/dynamics.hpp"

namespace sca {
struct PairDistance {};
class DistanceBackend {};
}  // namespace sca

std::size_t layoutProbeBackends() { return sca::dynamicsBackends().size() + sizeof(sca::BackendInfo); }
