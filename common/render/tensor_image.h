#pragma once
// Pictures of representation tensors (`bonnet-render --tensor`): what a raster or a sample
// holds, without h5dump. One panel per channel, each with a title and a colour bar: h on the
// diverging map with a symmetric range, other channels (log density, x, y, z) on the
// sequential map over their range.
//
// Sphere: the 20 faces of the level-0 icosahedron unfolded into a net (a cap of 5 triangles
// around the north vertex, a band of 10, a cap of 5 around the south one, viewed from
// outside); each pixel shows the tensor's value at its point of the sphere (the flat
// icosahedron point, normalized), so the 4^L patches of each net triangle appear as they are
// stored. Disk: the n x n grid of the square as stored (row i along y, drawn upward).
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "raster/representation.h"
#include "render/render.h"

namespace bonnet {

/// The net of the level-0 icosahedron: 20 triangles in the plane (edge length 1, x in
/// [0, 5.5], y in [−√3/2, √3]) with the icosahedron vertex (IcosphereGrid level 0) at each
/// corner, counter-clockwise as seen from outside the sphere.
struct IcosahedronNet {
  std::array<std::array<Eigen::Vector2d, 3>, 20> corners;
  std::array<std::array<int, 3>, 20> vertices;
  static const IcosahedronNet& get();
  /// The unit vector of net point q, or false when q lies in no triangle.
  bool sphere_point(const Eigen::Vector2d& q, Eigen::Vector3d& p) const;
};

struct TensorPictureOptions {
  std::string path;        ///< the representation file (raster, sample or stack)
  int index = -1;          ///< stack item to draw; −1: every item, one row each (at most 16)
  int panel_height = 320;  ///< pixels of each channel's panel (the net or the square)
};

/// The flags of TensorPictureOptions with their help: the one place they are described.
template <class F>
void for_each_option(TensorPictureOptions& o, F&& f) {
  f("tensor", o.path,
    "draw this representation file (.h5: a raster, a sample or a stack) instead of meshes");
  f("index", o.index, "--tensor on a stack: the item to draw (-1: all, one row each, <= 16)");
  f("tensor-height", o.panel_height, "--tensor: pixel height of each channel's panel");
}

/// Where render_tensor puts things: channel c's panel spans x in [panel_x(c), + width), y in
/// [top, top + height); panel pixel (x, y) shows net point (sphere) or square point (disk,
/// [−1, 1]², y up) panel_point(x, y).
struct TensorLayout {
  bool sphere = true;
  int width = 0, height = 0, top = 0, bar = 0, text_scale = 1;
  int panel_x(int c) const { return 4 + c * (width + bar); }
  Eigen::Vector2d panel_point(int x, int y) const;
  TensorLayout(const Representation& rep, int panel_height);
};

/// One row of panels (one per channel) for `rep`, captioned `caption`. h spans [−range,
/// range] (range 0: the 98th percentile of |h| over the tensor); the range used comes back in
/// `h_range` (0 when there is no h channel).
Image render_tensor(const Representation& rep, const std::string& caption, int panel_height,
                    double range, double* h_range = nullptr);

struct TensorPicture {
  Image image;
  std::string domain;
  std::vector<std::string> names, channels;      ///< the items drawn; the channel names
  double h_range = 0;                            ///< the h colour range (shared by all rows)
  std::vector<double> channel_min, channel_max;  ///< over the items drawn, per channel
  std::vector<std::string> inputs;               ///< the file read
  nlohmann::json quality;                        ///< the manifest's "quality": the above
};

/// Reads `options.path` (InvalidInputError naming the file: not a representation, index out
/// of range) and draws the chosen items, one row each, with one h range for all.
TensorPicture render_tensor_file(const TensorPictureOptions& options, double range);

}  // namespace bonnet
