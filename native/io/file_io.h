// Whole-file reading and crash-safe writing: outputs are written to a
// temporary file beside the target and renamed into place, so a failed or
// interrupted command never leaves a half-written file.
#pragma once

#include <string>

#include "core/result.h"

namespace bf::io {

Result<std::string> readTextFile(const std::string& path);
Status writeFileAtomic(const std::string& path, const std::string& bytes);

// For writers that need a path of their own (niftiio): write to tempPathFor(p),
// then commitTempFile(temp, p) renames it (or removes it on failure).
std::string tempPathFor(const std::string& path);
Status commitTempFile(const std::string& temp, const std::string& path);
void discardTempFile(const std::string& temp);

// Create a directory and its parents; fine if it exists.
Status makeDirectories(const std::string& path);

}  // namespace bf::io
