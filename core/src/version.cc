#include "anfis/core/version.h"

namespace anfis {

const char* Version() { return ANFIS_VERSION; }

}  // namespace anfis
