#pragma once
// The tests' targets are of the domain's own tessellation (the mesh itself, or its
// parameterization with its h): the options resolved as dirac-reconstruct --target-surface
// resolves them, with the areas a test sets kept as they are.
#include "recon/targets.h"

namespace bonnet::test {

inline DiracOptions resolved_for_own_target(DiracOptions o) {
  DiracTarget t;
  t.own_tessellation = true;
  t.face_areas = o.target_face_areas;
  const double area = o.target_area;
  o = resolve_options(o, t);
  o.target_area = area;
  return o;
}

}  // namespace bonnet::test
