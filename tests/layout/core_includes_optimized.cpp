// Compiled in the include context of core/: must NOT compile (layout_core_cannot_include_optimized).
#include "optimized/distance/ssv_query.hpp"
