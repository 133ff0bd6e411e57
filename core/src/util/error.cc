#include "anfis/core/util/error.h"

#include <utility>

namespace anfis {

namespace {
std::string Compose(const std::string& where, const std::string& what) {
  return where.empty() ? what : where + ": " + what;
}
}  // namespace

Error::Error(std::string where, std::string what)
    : std::runtime_error(Compose(where, what)), where_(std::move(where)), what_(std::move(what)) {}

namespace internal {

CheckFailure::CheckFailure(const char* file, int line, const char* condition)
    : where_(std::string(file) + ":" + std::to_string(line)) {
  stream_ << "internal check failed (" << condition << ")";
}

CheckFailure::~CheckFailure() noexcept(false) { throw Error(where_, stream_.str()); }

}  // namespace internal
}  // namespace anfis
