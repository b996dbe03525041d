#include "render/latent_plot.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>

#include "core/errors.h"
#include "eval/cluster.h"
#include "io/hdf5.h"
#include "render/plot.h"

namespace bonnet {

LatentPicture render_latent_files(const std::vector<std::string>& paths,
                                  const std::vector<std::string>& titles,
                                  const std::map<std::string, std::string>& class_of, int width,
                                  int height) {
  if (paths.empty()) throw InvalidInputError("render: --latent needs a file");
  std::vector<LatentCodes> files;
  std::set<std::string> all;
  auto class_name = [&](const std::string& path, const std::string& n) {
    if (class_of.empty()) return class_from_name(n);
    const auto it = class_of.find(n);
    if (it == class_of.end())
      throw InvalidInputError(file_message(path, "shape '" + n + "' is not in the class map"));
    return it->second;
  };
  for (const auto& p : paths) {
    files.push_back(read_latent_codes(p));
    for (const auto& n : files.back().names) all.insert(class_name(p, n));
  }
  LatentPicture pic;
  pic.classes.assign(all.begin(), all.end());

  std::vector<Image> images;
  for (size_t f = 0; f < files.size(); ++f) {
    const LatentCodes& lf = files[f];
    LatentPanel panel;
    panel.path = paths[f];
    panel.names = lf.names;
    for (const auto& n : lf.names)
      panel.labels.push_back(static_cast<int>(
          std::lower_bound(pic.classes.begin(), pic.classes.end(), class_name(paths[f], n)) -
          pic.classes.begin()));
    if (std::set<int>(panel.labels.begin(), panel.labels.end()).size() < 2)
      throw InvalidInputError(file_message(paths[f], "all shapes are of one class"));
    // The projection of sample --mode encode (pca_plane), so the picture matches latent.csv.
    const PcaPlane plane = pca_plane(lf.mu);
    const Eigen::MatrixXd& P = plane.points;
    panel.pc_variance = plane.variance;
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
      panel.pc1.push_back(P(i, 0));
      panel.pc2.push_back(P(i, 1));
    }
    panel.silhouette = silhouette_score(lf.mu, panel.labels);
    panel.silhouette_plane = silhouette_score(P, panel.labels);

    std::vector<PlotSeries> series;
    for (size_t c = 0; c < pic.classes.size(); ++c) {
      PlotSeries s;
      s.label = pic.classes[c];
      s.rgb = category_color(static_cast<int>(c));
      s.line = false;
      for (size_t i = 0; i < panel.labels.size(); ++i)
        if (panel.labels[i] == static_cast<int>(c)) {
          s.x.push_back(panel.pc1[i]);
          s.y.push_back(panel.pc2[i]);
        }
      if (!s.x.empty()) series.push_back(std::move(s));
    }
    char buf[160];
    panel.title = f < titles.size() && !titles[f].empty() ? titles[f] : paths[f];
    std::snprintf(buf, sizeof(buf), "%s: silhouette %.2f", panel.title.c_str(), panel.silhouette);
    PlotOptions o;
    o.width = width;
    o.height = height;
    o.title = buf;
    std::snprintf(buf, sizeof(buf), "PC1 (%.0f %% of the variance)", 100 * panel.pc_variance[0]);
    o.x_label = buf;
    std::snprintf(buf, sizeof(buf), "PC2 (%.0f %%)", 100 * panel.pc_variance[1]);
    o.y_label = buf;
    images.push_back(plot(series, o));
    pic.panels.push_back(std::move(panel));
  }
  pic.image =
      images.size() == 1 ? images[0] : contact_sheet(images, static_cast<int>(images.size()));
  return pic;
}

LatentPicture render_latent(const LatentPictureOptions& o, const SheetOptions& sheet) {
  auto [width, height] = picture_size(sheet.size, 200);
  if (sheet.size == SheetOptions().size) width = 640, height = 520;
  std::map<std::string, std::string> classes;
  std::vector<std::string> inputs;
  if (!o.classes.empty()) {
    classes = read_class_map(o.classes);
    inputs.push_back(o.classes);
  }
  LatentPicture pic =
      render_latent_files(o.paths, split_captions(sheet.captions), classes, width, height);
  inputs.insert(inputs.end(), o.paths.begin(), o.paths.end());
  pic.inputs = inputs;
  nlohmann::json panels = nlohmann::json::array();
  for (const auto& p : pic.panels)
    panels.push_back({{"latent", p.path},
                      {"title", p.title},
                      {"points", p.names.size()},
                      {"silhouette", p.silhouette},
                      {"silhouette_plane", p.silhouette_plane},
                      {"pc_variance", p.pc_variance}});
  pic.quality = {{"width", pic.image.width},
                 {"height", pic.image.height},
                 {"classes", pic.classes},
                 {"panels", panels}};
  return pic;
}

}  // namespace bonnet
