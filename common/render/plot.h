#pragma once
// Line and scatter plots as PNG images (loss curves, latent scatter plots): axes with ticks
// and numeric labels, a title, axis labels and a legend, drawn with the 5x7 font of render/.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "render/render.h"

namespace bonnet {

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
  Eigen::Vector3i rgb{31, 119, 180};
  bool line = true;  ///< connect the points; false: markers only
};

struct PlotOptions {
  int width = 800, height = 560;
  std::string title, x_label, y_label;
  bool log_y = false;  ///< logarithmic y axis (non-positive values are left out)
};

/// Where plot() put its axes: data point (x, y) lands on pixel (pixel_x(x), pixel_y(y)).
struct PlotFrame {
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;  ///< the axis ranges (log10 units on a log axis)
  int left = 0, right = 0, top = 0, bottom = 0;
  int pixel_x(double x) const;
  int pixel_y(double y) const;  ///< y in axis units
};

/// The plot of every series on shared axes (range = the data's, padded by 5 %).
/// Throws InvalidInputError when no series has a finite point.
Image plot(const std::vector<PlotSeries>& series, const PlotOptions& options,
           PlotFrame* frame = nullptr);

/// Colour k of a qualitative palette (Tableau 10, repeating), for one series per class.
Eigen::Vector3i category_color(int k);

}  // namespace bonnet
