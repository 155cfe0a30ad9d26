// Atomic file output: a crash or a bad input never leaves a half-written file.
#pragma once

#include <filesystem>
#include <string_view>

namespace crashlab::core {

// Writes `contents` to `path` through a temporary file in the same directory,
// then renames it into place. Creates the parent directory if needed.
// Throws InputError (naming `path`) when the file cannot be written.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view contents);

}  // namespace crashlab::core
