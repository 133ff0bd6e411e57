// Test support for end-to-end tests of the `anfis` binary (ANFIS_CLI, set by CMake): a fixture
// with a fresh folder per test (ScratchDirTest), removed afterwards, that runs the binary with
// arguments and keeps its exit code, stdout and stderr. Run from the source tree, as CTest does.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>

#include "anfis/core/util/atomic_file.h"
#include "support/scratch_dir.h"

namespace anfis {

struct CliOutcome {
  int exit_code = -1;
  std::string out;
  std::string err;
};

class CliTest : public test::ScratchDirTest {
 protected:
  explicit CliTest(std::string prefix) : test::ScratchDirTest(std::move(prefix)) {}

  // `anfis <args>` (args as the shell reads them).
  CliOutcome Anfis(const std::string& args) const {
    const std::string out = Path("stdout.txt"), err = Path("stderr.txt");
    const std::string command = std::string(ANFIS_CLI) + " " + args + " >" + out + " 2>" + err;
    const int status = std::system(command.c_str());
    CliOutcome o;
    o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    o.out = ReadFile(out);
    o.err = ReadFile(err);
    return o;
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
};

}  // namespace anfis
