// Compiled in the include context of tools/: must NOT compile (layout_tools_cannot_include_core);
// the command-line program uses the library's public interface only.
#include "core/cycle_frame.hpp"
