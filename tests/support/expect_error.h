// ExpectError, the expectation on anfis::Error that the core/ suites share (JSON access, model
// files, exchange formats): the error's place (file:line or JSON path) and a word of its message.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "anfis/core/util/error.h"

namespace anfis::test {

// Runs `f`, expects an anfis::Error whose place satisfies `match` and whose message contains
// `word`.
template <typename F, typename Match>
void ExpectErrorWhere(F f, Match match, const std::string& where, const std::string& word) {
  try {
    f();
    ADD_FAILURE() << "no error (expected " << where << ": ..." << word << "...)";
  } catch (const Error& e) {
    EXPECT_TRUE(match(e.where())) << e.what() << " (expected the place " << where << ")";
    EXPECT_NE(e.what_only().find(word), std::string::npos) << e.what();
  }
}

// Runs `f`, expects an anfis::Error at exactly `where` whose message contains `word`.
template <typename F>
void ExpectError(F f, const std::string& where, const std::string& word) {
  ExpectErrorWhere(
      f, [&where](const std::string& w) { return w == where; }, where, word);
}

// The same, with `where_part` anywhere in the error's place (a place with a temporary path).
template <typename F>
void ExpectErrorNear(F f, const std::string& where_part, const std::string& word) {
  ExpectErrorWhere(
      f, [&where_part](const std::string& w) { return w.find(where_part) != std::string::npos; },
      where_part, word);
}

}  // namespace anfis::test
