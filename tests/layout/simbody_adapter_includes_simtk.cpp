// Compiled in the include context of the Simbody adapter (sca_simbody, C++20): must NOT compile
// (layout_simbody_adapter_cannot_include_simtk); Simbody's headers are for sca_simbody_simtk only.
#include "backends/simbody/simtk_headers.hpp"
