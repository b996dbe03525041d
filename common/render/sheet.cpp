#include "render/sheet.h"

#include <cstdio>
#include <sstream>

#include "core/errors.h"
#include "eval/metrics.h"
#include "mesh/io.h"
#include "mesh/topology.h"

namespace bonnet {

Sheet render_sheet(const std::vector<std::string>& paths, const SheetOptions& o) {
  RenderOptions view = o.view;
  if (std::sscanf(o.size.c_str(), "%dx%d", &view.width, &view.height) != 2 || view.width <= 0 ||
      view.height <= 0)
    throw InvalidInputError("--size '" + o.size + "': expected WIDTHxHEIGHT");
  std::vector<std::string> captions;
  std::stringstream ss(o.captions);
  for (std::string c; std::getline(ss, c, ',');) captions.push_back(c);

  Sheet sheet;
  MeshChecks checks;
  checks.reject_degenerate = false;  // reconstructions may hold tiny faces
  Mesh reference;
  if (!o.align_to.empty()) {
    reference = read_mesh(o.align_to, nullptr, checks);
    sheet.inputs.push_back(o.align_to);
  }
  std::vector<Mesh> meshes;
  std::vector<Eigen::VectorXd> values;
  Eigen::Index total = 0;
  for (const auto& path : paths) {
    meshes.push_back(read_mesh(path, nullptr, checks));
    sheet.inputs.push_back(path);
    values.push_back(face_colors(meshes.back(), view.color));
    total += values.back().size();
  }
  if (view.range <= 0 && view.color == ColorBy::kH) {
    Eigen::VectorXd all(total);
    Eigen::Index at = 0;
    for (const auto& v : values) {
      all.segment(at, v.size()) = v;
      at += v.size();
    }
    view.range = automatic_range(all, view.color);
  }
  std::vector<Image> pictures;
  for (size_t k = 0; k < meshes.size(); ++k) {
    const Eigen::MatrixXd V =
        o.align_to.empty() ? vertex_matrix(meshes[k]) : aligned_vertices(reference, meshes[k]);
    RenderOptions v = view;
    v.caption = k < captions.size() ? captions[k] : "";
    pictures.push_back(render_mesh(V, face_matrix(meshes[k]), values[k], v));
  }
  const int columns = o.columns > 0 ? o.columns : static_cast<int>(pictures.size());
  sheet.image = o.layout == SheetLayout::kTriangle ? triangle_sheet(pictures)
                : pictures.size() == 1             ? pictures[0]
                                                   : contact_sheet(pictures, columns);
  sheet.range = view.range;
  return sheet;
}

}  // namespace bonnet
