// The FDI logic built as firmware builds it.
// Compiled by tests/runtime/CMakeLists.txt as firmware compiles (anfis_add_freestanding_check:
// every warning an error, no exceptions, no RTTI), with explicit instantiations.
#include <cstdint>

#include "anfis/runtime/fdi_logic.h"
namespace anfis::runtime {
template SensorDecision<float> ComputeSensorDecision<float>(float, float, float);
template SensorDecision<double> ComputeSensorDecision<double>(double, double, double);
template MmoDecision<float> ComputeMmoDecision<float>(float, float, float, float, float,
                                                      const MmoThresholds<float>&, FuMode, bool);
template MmoDecision<double> ComputeMmoDecision<double>(double, double, double, double, double,
                                                        const MmoThresholds<double>&, FuMode, bool);
template class ActuatorDetector<float>;
template class ActuatorDetector<double>;
template class SensorAlarms<float>;
template class SensorAlarms<double>;
template class LiveZeroMonitor<float>;
template class LiveZeroMonitor<double>;
template class FaultConfirmation<float>;
template class FaultConfirmation<double>;
template class FaultConfirmation<float, std::uint8_t>;
template class FaultConfirmation<double, std::uint16_t>;
}  // namespace anfis::runtime
