// write_samples(): the files of bonnet-sample (learn/vae.h). LibTorch-free.
#include <cstdio>
#include <sstream>

#include "core/errors.h"
#include "core/files.h"
#include "io/hdf5.h"
#include "learn/vae.h"

namespace bonnet {

nlohmann::json write_samples(const std::string& dir, const SampleResult& r,
                             StagedOutputs& outputs) {
  const std::string index = outputs.stage(dir + "/samples.json");
  nlohmann::json j;
  if (!r.samples.empty()) {
    j["samples"] = nlohmann::json::array();
    for (const Sample& s : r.samples) {
      write_representation(outputs.stage(dir + "/" + s.id + ".h5"), s.rep);
      j["samples"].push_back({{"id", s.id},
                              {"file", s.id + ".h5"},
                              {"vertex_count", s.rep.vertex_count},
                              {"surface_area", s.rep.surface_area},
                              {"mix", s.mix},
                              {"z", s.z}});
    }
  } else {
    const int64_t N = static_cast<int64_t>(r.mu.size());
    const int64_t Z = N > 0 ? static_cast<int64_t>(r.mu[0].size()) : 0;
    Tensor mu{{N, Z}, {}}, pc{{N, 2}, {}};
    for (int64_t i = 0; i < N; ++i) {
      mu.data.insert(mu.data.end(), r.mu[static_cast<size_t>(i)].begin(),
                     r.mu[static_cast<size_t>(i)].end());
      pc.data.push_back(static_cast<float>(r.pc[static_cast<size_t>(i)][0]));
      pc.data.push_back(static_cast<float>(r.pc[static_cast<size_t>(i)][1]));
    }
    {
      H5File f = H5File::create(outputs.stage(dir + "/latent.h5"));
      f.write_tensor("mu", mu, false);
      f.write_tensor("pc", pc, false);
      f.write_strings("names", r.names);
      f.close();
    }
    std::ostringstream csv;
    csv << "name,pc1,pc2";
    for (int64_t k = 0; k < Z; ++k) csv << ",z" << k;
    csv << "\n";
    char buf[32];
    for (int64_t i = 0; i < N; ++i) {
      const auto& p = r.pc[static_cast<size_t>(i)];
      std::snprintf(buf, sizeof(buf), "%.9g,%.9g", p[0], p[1]);
      csv << r.names[static_cast<size_t>(i)] << "," << buf;
      for (double v : r.mu[static_cast<size_t>(i)]) {
        std::snprintf(buf, sizeof(buf), ",%.9g", v);
        csv << buf;
      }
      csv << "\n";
    }
    write_file(outputs.stage(dir + "/latent.csv"), csv.str());
    j = {{"names", r.names}, {"pc", r.pc}, {"pc_variance", r.pc_variance}};
  }
  write_file(index, j.dump(2) + "\n");
  nlohmann::json q = {{"count", r.samples.empty() ? r.names.size() : r.samples.size()}};
  if (!r.pc_variance.empty()) q["pc_variance"] = r.pc_variance;
  return q;
}

}  // namespace bonnet
