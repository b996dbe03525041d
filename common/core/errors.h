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

/// `text` fit for a one-line message: control bytes (a newline quoted from a corrupt file) as
/// \xHH, and at most `max_bytes` of it, so that what a reader quotes from the file cannot
/// break the line or flood the terminal.
inline std::string one_line(const std::string& text, size_t max_bytes = 400) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (out.size() >= max_bytes) return out + "...";
    if (c < 0x20 || c == 0x7f) {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += ch;
    }
  }
  return out;
}

/// "path: message", the one-line form every error uses (the message through one_line()).
inline std::string file_message(const std::string& path, const std::string& message) {
  return path.empty() ? one_line(message) : path + ": " + one_line(message);
}

}  // namespace bonnet
