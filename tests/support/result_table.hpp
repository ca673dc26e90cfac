#pragma once
/// @file
/// Tables that tests write for results/ (scripts/run-bench.sh), so README figures come from there.

#include <string>

namespace sca::test {

/// Prints `markdown` and, when SCA_RESULTS_DIR is set (scripts/run-bench.sh sets it to results/),
/// also writes it to SCA_RESULTS_DIR/`file`.
void reportResult(const std::string& file, const std::string& markdown);

}  // namespace sca::test
