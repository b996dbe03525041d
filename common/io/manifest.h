#pragma once
// The JSON manifest every stage writes beside its outputs (schemas/manifest.schema.json).
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace bonnet {

using Json = nlohmann::json;

struct FileRecord {
  std::string path;
  std::string sha256;
  int64_t bytes = 0;
};

struct Manifest {
  std::string stage;                      ///< e.g. "remesh"
  std::string version;                    ///< Bonnet version
  Json params = Json::object();           ///< canonical resolved parameters (sorted keys)
  std::vector<std::string> command_line;  ///< argv as given
  std::vector<FileRecord> inputs;
  std::vector<FileRecord> outputs;
  double wall_time_s = 0;
  double peak_rss_mib = 0;
  Json quality = Json::object();  ///< stage-specific figures (documented per stage)

  Json to_json() const;
};

/// Hash and size of a file (IOError if unreadable).
FileRecord file_record(const std::string& path);

/// Peak resident set size of this process so far, MiB.
double peak_rss_mib();

/// Canonical text of JSON: sorted keys, no whitespace (what stamps and manifests hash).
std::string canonical_json(const Json& j);

}  // namespace bonnet
