#include "anfis/core/util/error.h"

#include <locale>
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
  // Numbers streamed into the message print as in the C locale, whatever the global locale
  // (number_format.h); the stream copies the global one when it is made.
  stream_.imbue(std::locale::classic());
  stream_ << "internal check failed (" << condition << ")";
}

CheckFailure::~CheckFailure() noexcept(false) { throw Error(where_, stream_.str()); }

}  // namespace internal
}  // namespace anfis
