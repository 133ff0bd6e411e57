// The analytic gradient built as firmware builds it.
// Compiled by tests/runtime/CMakeLists.txt as firmware compiles (anfis_add_freestanding_check:
// every warning an error, no exceptions, no RTTI), with explicit instantiations.
#include "anfis/runtime/sugeno_gradient.h"
namespace anfis::runtime {
template SugenoStatus SugenoEvaluateWithGradient<float>(const SugenoView<float>&, const float*,
                                                        float*, float*, float*, float*);
template SugenoStatus SugenoEvaluateWithGradient<double>(const SugenoView<double>&, const double*,
                                                         double*, double*, double*, double*);
}  // namespace anfis::runtime
