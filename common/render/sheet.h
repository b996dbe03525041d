#pragma once
// The `render` stage's job: meshes read from files, optionally aligned to a reference, drawn
// with one colour range and tiled into a contact sheet with captions.
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "render/render.h"

namespace bonnet {

enum class SheetLayout { kGrid, kTriangle };
NLOHMANN_JSON_SERIALIZE_ENUM(SheetLayout,
                             {{SheetLayout::kGrid, "grid"}, {SheetLayout::kTriangle, "triangle"}})

struct SheetOptions {
  RenderOptions view;
  std::string size = "400x400";
  std::string captions;
  int columns = 0;
  SheetLayout layout = SheetLayout::kGrid;
  std::string align_to;
};

/// The flags of SheetOptions with their help: the one place they are described.
template <class F>
void for_each_option(SheetOptions& o, F&& f) {
  for_each_option(o.view, f);
  f("size", o.size, "WIDTHxHEIGHT of each picture");
  f("captions", o.captions, "comma-separated captions, one per mesh ('\\,': a comma in one)");
  f("columns", o.columns, "contact sheet columns (0: all in one row)");
  f("layout", o.layout,
    "grid (--columns) | triangle (k(k+1)/2 pictures: the order of sample --mode interpolate "
    "on 3 shapes)");
  f("align-to", o.align_to, "reference mesh every input is rigidly aligned to first");
}

struct Sheet {
  Image image;
  double range = 0;                 ///< the h colour range used (shared by all pictures)
  std::vector<std::string> inputs;  ///< every file read
  nlohmann::json quality;           ///< the manifest's "quality": size, meshes, colour, range
};

/// Renders the meshes at `paths`. Throws InvalidInputError (bad size, unreadable meshes).
Sheet render_sheet(const std::vector<std::string>& paths, const SheetOptions& options);

/// --size: "WIDTHxHEIGHT", each side >= min_side. Throws InvalidInputError.
std::pair<int, int> picture_size(const std::string& size, int min_side = 1);

/// --captions: the comma-separated list, split; "\," is a comma inside a caption.
std::vector<std::string> split_captions(const std::string& captions);

}  // namespace bonnet
