#pragma once
// Headless pictures of meshes (the `render` stage): a small software rasterizer with a
// z-buffer, orthographic view and two-sided Lambert shading, faces coloured by the mean
// curvature half-density h (diverging blue–white–red, symmetric range, with a colour bar) or
// by log vertex density (sequential), like the paper's figures. Several pictures tile into a
// contact sheet with captions.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "mesh/mesh.h"

namespace bonnet {

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  ///< row-major, 3 bytes per pixel, top row first
  Eigen::Vector3i pixel(int x, int y) const;
};

enum class ColorBy { kH, kDensity, kNone };
NLOHMANN_JSON_SERIALIZE_ENUM(ColorBy, {{ColorBy::kH, "h"},
                                       {ColorBy::kDensity, "density"},
                                       {ColorBy::kNone, "none"}})

struct RenderOptions {
  int width = 800, height = 800;
  ColorBy color = ColorBy::kH;
  double range = 0;  ///< h: colours span [−range, range]; 0 = the 98th percentile of |h|
  double azimuth_deg = 30;
  double elevation_deg = 20;
  bool color_bar = true;
  std::string caption;
};

/// The flags of RenderOptions with their help: the one place they are described.
template <class F>
void for_each_option(RenderOptions& o, F&& f) {
  f("color", o.color, "h | density | none");
  f("azimuth", o.azimuth_deg, "view direction about the y axis (degrees)");
  f("elevation", o.elevation_deg, "view elevation (degrees)");
  f("range", o.range, "h colour range [-r, r] (0: the 98th percentile of |h|, shared by all)");
}

/// Per-face values the colouring uses: h (the mesh's own) or log(1 / vertex area) averaged
/// per face. Empty for ColorBy::None.
Eigen::VectorXd face_colors(const Mesh& mesh, ColorBy color);

/// The automatic range of RenderOptions::range for these values.
double automatic_range(const Eigen::VectorXd& values, ColorBy color);

/// Renders `vertices` (#V x 3) with `faces`; `values` per face (or empty). The shape is centred
/// and scaled to fit. Background white.
Image render_mesh(const Eigen::MatrixXd& vertices, const Eigen::MatrixXi& faces,
                  const Eigen::VectorXd& values, const RenderOptions& options);

/// Tiles pictures (all of one size) in `columns` columns on a white background.
Image contact_sheet(const std::vector<Image>& images, int columns);

/// Tiles k(k+1)/2 pictures as a triangle: rows of k, k−1, ..., 1, each row shifted half a
/// picture right (the order of `sample --mode interpolate` on three shapes: row i holds the
/// mixes with weight i/(k−1) on the second shape, the apex is the second shape itself).
/// Throws InvalidInputError for a count that is no triangle number.
Image triangle_sheet(const std::vector<Image>& images);

/// Writes an 8-bit RGB PNG directly at `path`. Throws IOError.
void write_png(const std::string& path, const Image& image);

/// Diverging blue–white–red (the end points of Moreland's cool-warm map), t in [−1, 1]; RGB
/// 0..255.
Eigen::Vector3d diverging_color(double t);
/// Sequential dark blue – teal – yellow (viridis-like), t in [0, 1].
Eigen::Vector3d sequential_color(double t);

/// Sets one pixel (ignored outside the image).
void put_pixel(Image& image, int x, int y, const Eigen::Vector3d& rgb);

/// A vertical colour bar, top-left (x, y), w x h pixels, from `bottom` to `top` (diverging or
/// sequential), with its end and middle values and a title above, text scale `ts`.
void draw_color_bar(Image& image, int x, int y, int w, int h, double bottom, double top,
                    bool diverging, const std::string& title, int ts);

/// Draws text (5x7 font scaled by `scale`) with its top-left corner at (x, y).
void draw_text(Image& image, int x, int y, const std::string& text, int scale,
               const Eigen::Vector3i& rgb);

}  // namespace bonnet
