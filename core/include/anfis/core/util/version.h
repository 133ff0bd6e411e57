// The tool version written into logs, models and generated code.
#pragma once

namespace anfis {

// "anfis 0.1.0"-style version string, from the CMake project version.
const char* Version();

}  // namespace anfis
