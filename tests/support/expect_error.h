// ExpectError, the expectation on anfis::Error that the core/ suites share (JSON access, model
// files, exchange formats): the error's place (file:line or JSON path) and a word of its message.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "anfis/core/util/error.h"

namespace anfis::test {

// Runs `f`, expects an anfis::Error at exactly `where` whose message contains `word`.
template <typename F>
void ExpectError(F f, const std::string& where, const std::string& word) {
  try {
    f();
    ADD_FAILURE() << "no error (expected " << where << ": ..." << word << "...)";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), where) << e.what();
    EXPECT_NE(e.what_only().find(word), std::string::npos) << e.what();
  }
}

}  // namespace anfis::test
