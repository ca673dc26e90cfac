// Compiled in the include context of reference/: must NOT compile (layout_reference_cannot_include_optimized).
#include "optimized/pipeline/optimized_pipeline.hpp"
