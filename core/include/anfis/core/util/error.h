// The one exception type of host-side code, and the invariant check macro.
//
// Host code throws anfis::Error only at I/O and validation boundaries. An Error carries *where*
// (a file and line, a file and JSON path, or a command-line option) and *what* went wrong; cli/
// catches it, prints "error: <where>: <what>" and exits non-zero. runtime/ never throws.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace anfis {

class Error : public std::runtime_error {
 public:
  Error(std::string where, std::string what);

  // Where the problem is: "data/log.csv:12:3", "models/plant/ttilp.json: /k1_cm3_per_pct_s",
  // "--duration". May be empty when no place applies.
  const std::string& where() const { return where_; }
  // What is wrong, without the place.
  const std::string& what_only() const { return what_; }

 private:
  std::string where_;
  std::string what_;
};

namespace internal {

// Collects a message with operator<< and throws an Error when it goes out of scope.
class CheckFailure {
 public:
  CheckFailure(const char* file, int line, const char* condition);
  [[noreturn]] ~CheckFailure() noexcept(false);
  template <typename T>
  CheckFailure& operator<<(const T& value) {
    stream_ << value;
    return *this;
  }

 private:
  std::string where_;
  std::ostringstream stream_;
};

}  // namespace internal
}  // namespace anfis

// ANFIS_CHECK(cond) << "message": an invariant of host code; throws anfis::Error naming the
// source location and the condition when it does not hold. Not for runtime/.
#define ANFIS_CHECK(condition) \
  if (condition) {             \
  } else                       \
    ::anfis::internal::CheckFailure(__FILE__, __LINE__, #condition)
