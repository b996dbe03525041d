#pragma once
// The latent clustering figure (`bonnet-render --latent`): the latent means of a dataset
// (latent.h5 of `bonnet-sample --mode encode`) projected to their two principal components,
// one colour per class, with the silhouette score of the classes in the full latent space
// and in the plane. Several files (the curvature model and the coordinate baseline) become
// panels side by side.
#include <map>
#include <string>
#include <vector>

#include "eval/cluster.h"
#include "render/render.h"
#include "render/sheet.h"

namespace bonnet {

struct LatentPanel {
  std::string path, title;
  std::vector<std::string> names;
  std::vector<int> labels;          ///< index into LatentPicture::classes
  std::vector<double> pc1, pc2;     ///< the points drawn
  std::vector<double> pc_variance;  ///< share of the latent variance of PC1, PC2
  double silhouette = 0;            ///< of the labels on the latent means (all dimensions)
  double silhouette_plane = 0;      ///< on (PC1, PC2)
};

struct LatentPicture {
  Image image;
  std::vector<std::string> classes;  ///< sorted; colour k = category_color(k)
  std::vector<LatentPanel> panels;
  std::vector<std::string> inputs;  ///< every file read (render_latent)
  nlohmann::json quality;           ///< the manifest's "quality" (render_latent)
};

struct LatentPictureOptions {
  std::vector<std::string> paths;  ///< latent.h5 files, one panel each
  std::string classes;             ///< JSON {"shape": "class"}; empty: names less their digits
};

/// The flags of LatentPictureOptions with their help: the one place they are described.
template <class F>
void for_each_option(LatentPictureOptions& o, F&& f) {
  f("latent", o.paths,
    "draw these latent files (latent.h5 of sample --mode encode), one panel each, instead of "
    "meshes");
  f("classes", o.classes,
    "--latent: JSON {\"shape\": \"class\"} (default: the name less its trailing digits, '_' "
    "and '-')");
}

/// Reads each latent file (InvalidInputError naming it: not a latent file, fewer than 3
/// points, a name missing from `class_of` when that is not empty, fewer than 2 classes) and
/// draws one scatter panel per file, width x height each, titled `titles[k]` (default: the
/// file name) with its silhouette score.
LatentPicture render_latent_files(const std::vector<std::string>& paths,
                                  const std::vector<std::string>& titles,
                                  const std::map<std::string, std::string>& class_of, int width,
                                  int height);

/// The `--latent` mode: render_latent_files with the sheet's --captions as titles and its
/// --size per panel (the default 400x400 of a mesh picture becomes 640x520: a scatter wants
/// more room), the class map read from options.classes; fills inputs and quality.
LatentPicture render_latent(const LatentPictureOptions& options, const SheetOptions& sheet);

}  // namespace bonnet
