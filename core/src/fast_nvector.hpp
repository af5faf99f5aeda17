#pragma once
// Optimised operations for a SUNDIALS serial N_Vector (private to core/src).
//
// Debian's SUNDIALS 6.4.1 packages are built without optimisation: the serial vector kernels are
// -O0 code (every local on the stack), and CVODES calls them about 50 times per step on gaitid's
// 18-entry state. use_fast_serial_ops replaces the hot kernels of one serial vector with -O3
// loops computing the same values in the same order; every vector CVODES clones from it inherits
// them. The content layout stays the serial one, so N_VGetArrayPointer and friends keep working.
#include <nvector/nvector_serial.h>

namespace gaitid::core::detail {

void use_fast_serial_ops(N_Vector v);

}  // namespace gaitid::core::detail
