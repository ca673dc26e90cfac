// Compiled in the include context of sim/: must NOT compile (layout_sim_cannot_include_core);
// the simulator is a client of the library's public interface (and the Simbody simulator's).
#include "core/formulas.hpp"
