// bonnet-place DOMAIN.ply MAP.ply SURFACE.ply -o PLACED.ply
// Carries a domain mesh (a cvt output: face fields h, target_area) onto the surface through
// the surface's aligned map, and reports how far the domain's targets are from the placed
// mesh's own h and areas: the part of a round trip's error that the tensor and cvt put into
// the flow's target (common/recon/placement.h, docs/stages/place.md). The output carries face
// fields "h" (the placed mesh's own), "target_h" and "target_area" (the domain's), so
// `dirac-reconstruct DOMAIN --target-surface PLACED` runs the flow toward the surface itself.
#include "cli/stage_app.h"
#include "core/errors.h"
#include "mesh/io.h"
#include "mesh/topology.h"
#include "recon/placement.h"

int main(int argc, char** argv) {
  using namespace bonnet;
  StageApp app("place", "Carry a domain mesh onto a surface through its aligned map");
  std::string domain_path, map_path, surface_path;
  app.input("domain", domain_path, "domain mesh with face field h (a cvt output)");
  app.input("map", map_path, "the surface's aligned map (align output)");
  app.input("surface", surface_path, "the surface (the remesh the map was made from)");

  return app.run(argc, argv, [&](StageRun& run) {
    MeshChecks relaxed;
    relaxed.reject_degenerate = false;  // conformal maps shrink protrusions to tiny triangles
    MeshFields fields;
    const Mesh domain = read_mesh(domain_path, &fields, relaxed);
    const Mesh map = read_mesh(map_path, nullptr, relaxed);
    const Mesh surface = read_mesh(surface_path, nullptr, relaxed);
    for (const auto& p : {domain_path, map_path, surface_path}) run.add_input(p);
    const ScalarField* h = fields.find_face("h");
    if (!h) throw InvalidInputError(file_message(domain_path, "no face field 'h'"));
    const ScalarField* areas = fields.find_face("target_area");
    const Eigen::VectorXd target_areas = areas ? areas->vector() : Eigen::VectorXd();
    const Placement p = place_on_surface(domain, h->vector(), target_areas, map, surface);
    MeshFields of;
    of.set_face("h", p.surface_h);
    of.set_face("target_h", h->vector());
    if (areas) of.set_face("target_area", target_areas);
    write_ply(run.outputs.stage(run.output), p.mesh, of);
    const PlacementReport& r = p.report;
    run.manifest.quality = {{"willmore_target", r.willmore_target},
                            {"willmore_surface", r.willmore_surface},
                            {"relative_willmore", r.relative_willmore},
                            {"relative_willmore_smoothed", r.relative_willmore_smoothed},
                            {"area_log_std", r.has_target_areas ? Json(r.area_log_std) : Json()}};
  });
}
