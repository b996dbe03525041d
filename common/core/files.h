#pragma once
// Writing a whole file with every failure reported: a stream's last buffer reaches the disk only
// when it is closed, so a full disk (or a file size limit) is seen at close, which an unchecked
// destructor would swallow.
#include <fstream>
#include <string>

#include "core/errors.h"

namespace bonnet {

/// Writes `bytes` to `path` (truncating) and closes it.
/// \throw IOError naming the file when it cannot be opened or not all of it was written.
inline void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw IOError(file_message(path, "cannot open for writing"));
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw IOError(file_message(path, "cannot write (disk full or file size limit?)"));
}

}  // namespace bonnet
