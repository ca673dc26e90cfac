// Compiled in the include context of core/: must NOT compile (layout_core_cannot_include_reference).
#include "reference/distance/gjk.hpp"
