#pragma once
// SHA-256 (FIPS 180-4) of files and strings, hex encoded; manifests record it for every input
// and output so the pipeline can rerun on content change rather than timestamps.
#include <cstdint>
#include <string>

namespace bonnet {

std::string sha256_hex(const std::string& data);
/// Throws IOError if the file cannot be read.
std::string sha256_file(const std::string& path);

}  // namespace bonnet
