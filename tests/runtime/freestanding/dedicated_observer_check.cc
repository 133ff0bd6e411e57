// The dedicated observer built as firmware builds it.
// Compiled by tests/runtime/CMakeLists.txt as firmware compiles (anfis_add_freestanding_check:
// every warning an error, no exceptions, no RTTI), with explicit instantiations.
#include "anfis/runtime/dedicated_observer.h"
namespace anfis::runtime {
using CheckCapacity = ObserverCapacity<8, 128, 16, 4>;
template class DedicatedObserver<float, CheckCapacity>;
template class DedicatedObserver<double, CheckCapacity>;
template bool ObserverTableFits<float, CheckCapacity>(const ObserverTable<float>&);
template bool ObserverTableFits<double, CheckCapacity>(const ObserverTable<double>&);
}  // namespace anfis::runtime
