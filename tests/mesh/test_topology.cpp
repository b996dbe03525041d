#include <catch2/catch.hpp>

#include "../helpers.h"
#include "core/errors.h"
#include "mesh/primitives.h"
#include "mesh/topology.h"

using namespace bonnet;

TEST_CASE("topology: generated shapes", "[topology]") {
  const TopologyInfo s = topology(icosphere(3));
  CHECK(s.vertices == 642);
  CHECK(s.genus == 0);
  CHECK(s.boundary_loops == 0);
  const TopologyInfo t = topology(torus(24, 12));
  CHECK(t.genus == 1);
  CHECK(t.euler == 0);
}

TEST_CASE("topology: real meshes have the documented genus and boundaries", "[topology]") {
  struct Case {
    const char* name;
    int genus, loops;
  };
  for (const Case c : {Case{"cow", 0, 0}, Case{"elephant", 3, 0}, Case{"knot", 1, 0},
                       Case{"femur", 2, 0}, Case{"mushroom", 0, 1}, Case{"nefertiti", 0, 1}}) {
    INFO(c.name);
    const TopologyInfo t = topology(read_mesh(test::mesh_path(c.name)));
    CHECK(t.genus == c.genus);
    CHECK(t.boundary_loops == c.loops);
    CHECK(t.components == 1);
  }
}

TEST_CASE("topology: pig has seven boundary loops", "[topology]") {
  const TopologyInfo t = topology(read_mesh(test::mesh_path("pig")));
  CHECK(t.boundary_loops == 7);
}

TEST_CASE("topology: generated disk is a valid disk", "[topology]") {
  const Mesh d = disk(10);
  const TopologyInfo t = topology(d);
  CHECK(t.vertices == 1 + 3 * 10 * 11);
  CHECK(t.faces == 6 * 10 * 10);
  CHECK(t.genus == 0);
  CHECK(t.boundary_loops == 1);
  CHECK(boundary_loop(d).size() == 60);
}
