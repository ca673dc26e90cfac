// Compiled in the include context of sca_simbody_simtk, but with NDEBUG defined
// (layout_simbody_headers_refuse_ndebug) or as C++20 (layout_simbody_headers_refuse_cxx20): must
// stop at simtk_headers.hpp's #error, the only guard between Simbody's headers and a build that
// crashes in realizeTopology or does not compile.
#include "backends/simbody/simtk_headers.hpp"
