// Errors the user can cause, each carrying the process exit code of design.md.
#pragma once

#include <stdexcept>
#include <string>

namespace freeflight::core {

/// Process exit codes (design.md): the contract with batch scripts.
enum class ExitCode : int {
  kOk = 0,         ///< done
  kInternal = 1,   ///< a bug: an invariant of the code failed
  kBadInput = 2,   ///< case file, command line or grid is wrong (or asks for what this build lacks)
  kDiverged = 3,   ///< the solution diverged (NaN or residual blow-up)
  kIoFailure = 4,  ///< a file could not be read or written, or a snapshot is corrupt
};

/// Base of every error with a user-facing message and an exit code.
class Error : public std::runtime_error {
 public:
  Error(ExitCode code, const std::string& message) : std::runtime_error(message), m_code(code) {}
  /// Exit code the program ends with when this error reaches main.
  ExitCode code() const { return m_code; }

 private:
  ExitCode m_code;
};

/// Bad case file, command line or grid (exit 2). The message already names what and where.
class InputError : public Error {
 public:
  explicit InputError(const std::string& message) : Error(ExitCode::kBadInput, message) {}
};

/// File-system or HDF5 failure (exit 4).
class IoError : public Error {
 public:
  explicit IoError(const std::string& message) : Error(ExitCode::kIoFailure, message) {}
};

/// The solution diverged (exit 3).
class DivergedError : public Error {
 public:
  explicit DivergedError(const std::string& message) : Error(ExitCode::kDiverged, message) {}
};

}  // namespace freeflight::core
