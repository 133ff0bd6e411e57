#include "anfis/core/util/version.h"

namespace anfis {

const char* Version() { return ANFIS_VERSION; }

}  // namespace anfis
