#pragma once
/// @file
/// Internal: backends register their factories here from their own translation unit, so adding
/// a backend touches no shared file. Used by the make*Backend functions of the public headers.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sca/distance.hpp"
#include "sca/dynamics.hpp"
#include "sca/pipeline.hpp"

namespace sca::detail {

template <class Interface, class... Args>
struct Registry {
  using Factory = std::function<std::unique_ptr<Interface>(Args...)>;
  struct Entry {
    BackendInfo info;
    Factory make;
  };
  static std::vector<Entry>& entries() {
    static std::vector<Entry> all;
    return all;
  }
  struct Registrar {
    Registrar(std::string name, std::string description, Factory make) {
      entries().push_back({{std::move(name), std::move(description)}, std::move(make)});
    }
  };
};

using DistanceRegistry = Registry<DistanceBackend, const Model&>;
using DynamicsRegistry = Registry<DynamicsBackend, const Model&>;
using PipelineRegistry = Registry<Pipeline, const Model&, const PipelineOptions&>;

}  // namespace sca::detail
