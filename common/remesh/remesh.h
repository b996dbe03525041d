#pragma once
// Isotropic remeshing with area equalization (the `remesh` stage).
//
// Botsch & Kobbelt 2004, "A remeshing approach to multiresolution modeling": rounds of
// split long edges / collapse short edges / valence-improving flips / tangential smoothing,
// with vertices projected back onto the input surface (boundary vertices onto the input
// boundary). The target edge length adapts so the vertex count reaches the target, and a
// final pass of single splits/collapses makes it exact. An area-equalization pass then moves
// vertices tangentially so that triangle areas become nearly equal, which the area
// calibration of the reconstruction assumes (DESIGN.md §5). Topology is preserved.
#include <functional>
#include <string>

#include "mesh/mesh.h"

namespace bonnet {

struct RemeshOptions {
  int target_vertices = 5000;          ///< N, the vertex count to reach (exactly, when possible)
  int iterations = 10;                 ///< split/collapse/flip/smooth rounds
  int equalize_iterations = 40;        ///< area-equalization rounds after the isotropic rounds
  double equalize_step = 0.5;          ///< relaxation of each equalization move, (0, 1]
  bool project = true;                 ///< project vertices back onto the input surface
  double hausdorff_tolerance = 0.004;  ///< input points farther than this (relative to the
                                       ///< bounding-box diagonal) get a pinned vertex
  int refine_rounds = 2;               ///< rounds of that pinning (0 disables)
  double max_bend_degrees = 55;        ///< no operation creates a sharper bend between
                                       ///< neighbouring faces, unless the input is as sharp
                                       ///< there or the bend was already sharper
};

/// Progress callback: (round, total rounds).
using RemeshProgress = std::function<void(int, int)>;

/// Remeshes `input` (a validated manifold triangle mesh; boundaries allowed).
/// Throws InvalidInputError if target_vertices < 4 or the options are out of range.
Mesh remesh(const Mesh& input, const RemeshOptions& options, const RemeshProgress& progress = {});

}  // namespace bonnet

#include <nlohmann/json.hpp>

#include "geometry/quality.h"
#include "mesh/topology.h"

namespace bonnet {

/// The figures the `remesh` manifest reports.
struct RemeshQuality {
  TopologyInfo input_topology, output_topology;
  TriangleQuality triangles;
  double hausdorff_relative = 0;        ///< two-sided Hausdorff / input bounding-box diagonal
  double input_to_output_relative = 0;  ///< max distance of input samples to the output
  double output_to_input_relative = 0;  ///< max distance of output samples to the input
  double mean_distance_relative = 0;    ///< mean of the two one-sided mean distances / diagonal
};

RemeshQuality evaluate_remesh(const Mesh& input, const Mesh& output);
nlohmann::json to_json(const RemeshQuality& q);

}  // namespace bonnet
