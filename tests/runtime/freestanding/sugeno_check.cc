// The runtime forward pass built as firmware builds it.
// Compiled by tests/runtime/CMakeLists.txt as firmware compiles (anfis_add_freestanding_check:
// every warning an error, no exceptions, no RTTI), with explicit instantiations.
#include "anfis/runtime/sugeno.h"
namespace anfis::runtime {
template SugenoStatus SugenoEvaluate<float>(const SugenoView<float>&, const float*, float*, float*);
template SugenoStatus SugenoEvaluate<double>(const SugenoView<double>&, const double*, double*,
                                             double*);
template SugenoStatus ValidateSugenoView<float>(const SugenoView<float>&);
template SugenoStatus ValidateSugenoView<double>(const SugenoView<double>&);
template void SugenoConsequentRegressor<float>(const SugenoView<float>&, const float*, float*);
}  // namespace anfis::runtime
