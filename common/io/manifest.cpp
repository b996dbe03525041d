#include "io/manifest.h"

#include <sys/resource.h>

#include <filesystem>

#include "io/sha256.h"

namespace bonnet {

Json Manifest::to_json() const {
  auto files = [](const std::vector<FileRecord>& list) {
    Json a = Json::array();
    for (const auto& f : list)
      a.push_back({{"path", f.path}, {"sha256", f.sha256}, {"bytes", f.bytes}});
    return a;
  };
  return Json{{"schema", "bonnet-manifest/1"},
              {"stage", stage},
              {"version", version},
              {"params", params},
              {"command_line", command_line},
              {"inputs", files(inputs)},
              {"outputs", files(outputs)},
              {"wall_time_s", wall_time_s},
              {"peak_rss_mib", peak_rss_mib},
              {"quality", quality}};
}

FileRecord file_record(const std::string& path) {
  FileRecord r;
  r.path = path;
  r.sha256 = sha256_file(path);
  r.bytes = static_cast<int64_t>(std::filesystem::file_size(path));
  return r;
}

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is KiB on Linux
}

std::string canonical_json(const Json& j) {
  return j.dump();
}

}  // namespace bonnet
