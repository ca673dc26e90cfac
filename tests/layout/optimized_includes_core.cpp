// Compiled in the include context of optimized/ (layout_optimized_may_include_core): the core and
// the public interface are visible there.
#include "core/formulas.hpp"
#include "sca/pipeline.hpp"

double layoutProbe(double d) { return sca::core::repulsiveForce(d, {0.15, 25.0}); }
