// The whole FDI built as firmware builds it.
// Compiled by tests/runtime/CMakeLists.txt as firmware compiles (anfis_add_freestanding_check:
// every warning an error, no exceptions, no RTTI), with explicit instantiations.
#include "anfis/runtime/fdi_system.h"
namespace anfis::runtime {
using CheckCapacity = ObserverCapacity<8, 128, 16, 4>;
template class FdiSystem<float, CheckCapacity, 60>;
template class FdiSystem<double, CheckCapacity, 60>;
template FdiOutput<double> ConvertFdiOutput<double, float>(const FdiOutput<float>&);
template FdiOutput<float> ConvertFdiOutput<float, double>(const FdiOutput<double>&);
}  // namespace anfis::runtime
