// Whole-file reads and atomic writes.
//
// A file written here is either the complete new content or, when anything fails, the old file
// untouched: the content goes to a temporary file in the same folder, is flushed to disk, and
// is renamed over the target. A good model or log is never replaced by a half-written one.
#pragma once

#include <string>

namespace anfis {

// Reads a whole file; throws Error(path, ...) when it cannot.
std::string ReadFile(const std::string& path);

// Writes `contents` to `path` atomically (temporary file + fsync + rename). Creates no folders.
// Throws Error(path, ...) on failure, leaving any existing file as it was.
void WriteFileAtomically(const std::string& path, const std::string& contents);

}  // namespace anfis
