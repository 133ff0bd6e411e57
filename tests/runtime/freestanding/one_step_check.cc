// The one-step detector and identification built as firmware builds them.
// Compiled by tests/runtime/CMakeLists.txt as firmware compiles (anfis_add_freestanding_check:
// every warning an error, no exceptions, no RTTI), with explicit instantiations.
#include "anfis/runtime/one_step_detector.h"
#include "anfis/runtime/one_step_mmo.h"
namespace anfis::runtime {
template class OneStepDetector<float>;
template class OneStepDetector<double>;
template class OneStepMmo<float>;
template class OneStepMmo<double>;
}  // namespace anfis::runtime
