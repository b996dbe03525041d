#pragma once
// Typed exceptions. Stages map them to exit codes (see cli/stage_app.h):
//   InvalidInputError, TopologyError -> 3 (bad input the user must fix)
//   SolverError                      -> 4 (numerical failure)
//   IOError                          -> 1 (could not read/write the file system)
// Messages are one line and name the file when one is involved.
#include <stdexcept>
#include <string>

namespace bonnet {

/// Base of every Bonnet error.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The input violates a documented precondition (NaN, wrong shape, empty, truncated...).
class InvalidInputError : public Error {
 public:
  using Error::Error;
};

/// The mesh has the wrong topology (non-manifold, several components, wrong genus...).
class TopologyError : public InvalidInputError {
 public:
  using InvalidInputError::InvalidInputError;
};

/// A numerical method failed to converge or produced non-finite values.
class SolverError : public Error {
 public:
  using Error::Error;
};

/// The file system refused an operation (cannot create, rename, write).
class IOError : public Error {
 public:
  using Error::Error;
};

/// "path: message", the one-line form every error uses.
inline std::string file_message(const std::string& path, const std::string& message) {
  return path.empty() ? message : path + ": " + message;
}

}  // namespace bonnet
