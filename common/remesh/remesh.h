#pragma once
// Isotropic remeshing with area equalization (the `remesh` stage).
//
// Botsch & Kobbelt 2004, "A remeshing approach to multiresolution modeling": rounds of
// split long edges / collapse short edges / valence-improving flips / tangential smoothing,
// with vertices projected back onto the input surface (boundary vertices onto the input
// boundary). The target edge length adapts so the vertex count reaches the target, and a
// final pass of single splits/collapses makes it exact. An area-equalization pass then moves
// vertices tangentially so that triangle areas become nearly equal, which the area
// calibration of the reconstruction assumes (docs/design.md#area-calibration). Topology is
// preserved.
#include <functional>
#include <string>

#include "mesh/mesh.h"

namespace bonnet {

struct RemeshOptions {
  int target_vertices = 5000;
  int iterations = 10;
  int equalize_iterations = 40;
  double equalize_step = 0.5;
  bool project = true;  ///< project vertices back onto the input surface (not a flag)
  double hausdorff_tolerance = 0.004;
  int refine_rounds = 2;
  double pin_min_slot = 0;  ///< in edge lengths; 0: no slot test
  double max_bend_degrees = 55;
};

/// The flags of RemeshOptions with their help: the one place they are described.
template <class F>
void for_each_option(RemeshOptions& o, F&& f) {
  f("target-vertices", o.target_vertices, "N, the vertex count to reach (exactly, when possible)");
  f("iterations", o.iterations, "split/collapse/flip/smooth rounds");
  f("equalize-iterations", o.equalize_iterations, "area-equalization rounds after those");
  f("equalize-step", o.equalize_step, "relaxation of each equalization move, (0, 1]");
  f("hausdorff-tolerance", o.hausdorff_tolerance,
    "input points farther than this from the output (relative to the bounding-box diagonal) "
    "get a pinned vertex");
  f("refine-rounds", o.refine_rounds, "rounds of that pinning (0 disables)");
  f("pin-min-slot", o.pin_min_slot,
    "no pin in a slot of a closed surface narrower than this many edge lengths (the outside "
    "wall within half of it, one such width off the surface; 0 disables)");
  f("max-bend-degrees", o.max_bend_degrees,
    "no operation creates a sharper bend between neighbouring faces, unless the input is as "
    "sharp there or the bend was already sharper");
}

/// Progress callback: (round, total rounds).
using RemeshProgress = std::function<void(int, int)>;

/// Remeshes `input` (a validated manifold triangle mesh; boundaries allowed); the result has
/// the input's genus and boundary count. Throws InvalidInputError if target_vertices < 4 or
/// the options are out of range, SolverError (naming `path`) if the topology changed.
Mesh remesh(const Mesh& input, const RemeshOptions& options, const RemeshProgress& progress = {},
            const std::string& path = "");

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
