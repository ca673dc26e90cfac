#pragma once
/// @file
/// Errors at the boundary (model files, sizes, names). Inside the control cycle nothing throws:
/// outcomes are values (see pipeline.hpp).

#include <stdexcept>
#include <string>

namespace sca {

/// A model file is missing, malformed or inconsistent. what() names the file and, where known,
/// the line or element and what was expected: "justin.ssv.yaml:12: volume 'x': radius must be > 0".
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sca
