// The lean GJK (gjk_kernel.inc) for the baseline ISA: scalar support search.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "optimized/distance/ssv_query.hpp"

#define SCA_GJK_NAMESPACE gjk_scalar
#include "optimized/distance/gjk_kernel.inc"
#undef SCA_GJK_NAMESPACE
