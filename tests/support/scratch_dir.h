// Test support for the suites that write spec and scenario files: a fixture with a fresh
// folder per test (under the system's temporary folder, named after the process and the test),
// removed afterwards, and a writer of JSON files into it (atomic, as the tools write).
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "anfis/core/util/atomic_file.h"

namespace anfis::test {

class ScratchDirTest : public ::testing::Test {
 protected:
  explicit ScratchDirTest(std::string prefix) : prefix_(std::move(prefix)) {}
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           (prefix_ + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);  // left over by a crashed run
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // Writes `j` (2-space indent) to <dir>/<name> and returns the path.
  std::string Write(const std::string& name, const nlohmann::ordered_json& j) const {
    const std::string path = (dir_ / name).string();
    WriteFileAtomically(path, j.dump(2));
    return path;
  }

  std::filesystem::path dir_;

 private:
  std::string prefix_;
};

}  // namespace anfis::test
