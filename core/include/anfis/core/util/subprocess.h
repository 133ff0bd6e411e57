// Running another program (gnuplot for pictures, the C++ compiler for the generated FDI of a
// campaign): found in PATH like a shell would, started with posix_spawn (no shell, so no quoting
// problems), stdin from /dev/null, stdout and stderr into one messages file.
#pragma once

#include <string>
#include <vector>

namespace anfis {

// `program` when it contains a '/' and is executable, else the first executable regular file
// <dir>/program over the directories of PATH; "" when there is none.
std::string FindProgram(const std::string& program);

// Runs `program` (a path, see FindProgram) with `args` (argv[1..]) and waits for it. Its output
// goes to `messages_file` (created or truncated). Returns "" when it exited with status 0, else
// "exit status N" or "signal N". Throws Error(where, ...) when it cannot be started.
std::string RunProgram(const std::string& program, const std::vector<std::string>& args,
                       const std::string& messages_file, const std::string& where);

// The first `max_lines` non-blank lines of `text`, trimmed and joined with " | " ("no message"
// when there are none): a program's messages in an error text.
std::string MessageExcerpt(const std::string& text, int max_lines = 6);

}  // namespace anfis
