#pragma once
/// @file
/// The name and one-line description of a registered implementation: what distanceBackends(),
/// dynamicsBackends() and pipelineImplementations() list.

#include <string>

namespace sca {

struct BackendInfo {
  std::string name;         ///< what make*() takes
  std::string description;  ///< one line: method, library, allocation behaviour
};

}  // namespace sca
