// File-system helpers that never leave a half-written file under the real name.
#pragma once

#include <string>

namespace freeflight::core {

/// Creates `path` and its parents when missing; throws IoError when it cannot or when `path` is a file.
void ensure_directory(const std::string& path);

/// Writes `text` to `path` through a temporary file in the same folder and a rename, so that a crash
/// or a full disk leaves either the old file or the new one, never a mix. Throws IoError.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace freeflight::core
