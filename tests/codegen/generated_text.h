// Test support for the code generator's suites: reading the arrays of generated text.
#pragma once

#include <gtest/gtest.h>

#include <cstddef>
#include <string>
#include <vector>

namespace anfis::codegen_test {

// The literals of `inline constexpr <type> <name>[N] = {...};` in the generated text, as written.
std::vector<std::string> ArrayLiterals(const std::string& text, const std::string& name) {
  const std::size_t at = text.find(" " + name + "[");
  if (at == std::string::npos) {
    ADD_FAILURE() << "no array " << name;
    return {};
  }
  const std::size_t open = text.find('{', at), close = text.find("};", at);
  const std::size_t count = std::stoul(text.substr(at + name.size() + 2));
  std::vector<std::string> items;
  std::string body = text.substr(open + 1, close - open - 1);
  for (std::size_t pos = 0; pos <= body.size();) {
    std::size_t comma = body.find(',', pos);
    if (comma == std::string::npos) comma = body.size();
    std::string item = body.substr(pos, comma - pos);
    item.erase(0, item.find_first_not_of(" \n"));
    item.erase(item.find_last_not_of(" \n") + 1);
    if (!item.empty()) items.push_back(item);
    pos = comma + 1;
  }
  EXPECT_EQ(items.size(), count) << name;
  return items;
}

}  // namespace anfis::codegen_test
