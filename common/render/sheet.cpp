#include "render/sheet.h"

#include <cstdio>
#include <sstream>
#include <tuple>

#include "core/enum_names.h"
#include "core/errors.h"
#include "eval/metrics.h"
#include "mesh/io.h"
#include "mesh/topology.h"

namespace bonnet {

std::pair<int, int> picture_size(const std::string& size, int min_side) {
  int width = 0, height = 0;
  if (std::sscanf(size.c_str(), "%dx%d", &width, &height) != 2 || width < min_side ||
      height < min_side)
    throw InvalidInputError(
        "--size '" + size + "': expected WIDTHxHEIGHT" +
        (min_side > 1 ? ", >= " + std::to_string(min_side) + "x" + std::to_string(min_side)
                      : std::string()));
  return {width, height};
}

std::vector<std::string> split_captions(const std::string& captions) {
  std::vector<std::string> out;
  std::string c;
  for (size_t i = 0; i < captions.size(); ++i) {
    if (captions[i] == '\\' && i + 1 < captions.size() && captions[i + 1] == ',') {
      c += ',';  // "\," is a comma inside a caption
      ++i;
    } else if (captions[i] == ',') {
      out.push_back(c);
      c.clear();
    } else {
      c += captions[i];
    }
  }
  if (!c.empty()) out.push_back(c);
  return out;
}

Sheet render_sheet(const std::vector<std::string>& paths, const SheetOptions& o) {
  RenderOptions view = o.view;
  std::tie(view.width, view.height) = picture_size(o.size);
  const std::vector<std::string> captions = split_captions(o.captions);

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
  sheet.quality = {{"width", sheet.image.width},
                   {"height", sheet.image.height},
                   {"meshes", paths.size()},
                   {"color", enum_name(o.view.color)},
                   {"range", sheet.range}};
  return sheet;
}

}  // namespace bonnet
