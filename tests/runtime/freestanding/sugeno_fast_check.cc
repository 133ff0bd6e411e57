// The fast forward pass built as firmware builds it.
// Compiled by tests/runtime/CMakeLists.txt as firmware compiles (anfis_add_freestanding_check:
// every warning an error, no exceptions, no RTTI), with explicit instantiations.
#include "anfis/runtime/sugeno_fast.h"
namespace anfis::runtime {
template SugenoStatus SugenoEvaluateFast<float>(const SugenoView<float>&,
                                                const SugenoReciprocals<float>&, const float*,
                                                float*, float*);
template SugenoStatus SugenoEvaluateFast<double>(const SugenoView<double>&,
                                                 const SugenoReciprocals<double>&, const double*,
                                                 double*, double*);
template bool ComputeSugenoReciprocals<float>(const SugenoView<float>&, float*, float*);
template bool ComputeSugenoReciprocals<double>(const SugenoView<double>&, double*, double*);
template bool SugenoReciprocalsMatch<float>(const SugenoView<float>&,
                                            const SugenoReciprocals<float>&);
template bool SugenoReciprocalsMatch<double>(const SugenoView<double>&,
                                             const SugenoReciprocals<double>&);
}  // namespace anfis::runtime
