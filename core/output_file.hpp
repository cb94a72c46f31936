#pragma once
// Checks and reports for the files the core writes atomically (run and summary CSV).
#include <string>

namespace mpc {

// Whether `path` can be written as the atomic writers will write it, checked before any work
// (a long run must not be computed for an output that cannot be written). Nothing is left
// behind: an existing file is opened without truncation, a new one is created and removed.
// On failure returns false with the cause, naming the missing folder or the file and the
// system's reason for that very path, e.g. `folder "out/runs" does not exist`.
bool checkWritable(const std::string& path, std::string* error);

// Why writing `path` failed, for the atomic writers' messages: the system's reason for the
// final path when it cannot be opened for writing (a temporary file's error, e.g. "No such
// file or directory" for /proc/version, would mislead), else `fallback`.
std::string writeFailure(const std::string& path, const std::string& fallback);

}  // namespace mpc
