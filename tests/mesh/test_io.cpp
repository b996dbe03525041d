#include <catch2/catch.hpp>

#include <fstream>

#include "../helpers.h"
#include "core/errors.h"
#include "mesh/io.h"
#include "mesh/primitives.h"
#include "mesh/topology.h"

using namespace bonnet;

namespace {
std::string write_file(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}
const char* kTetraOff =
    "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
}  // namespace

TEST_CASE("io: binary PLY round trip keeps positions exactly and named fields", "[io]") {
  const std::string dir = test::scratch_dir("ply");
  const Mesh m = icosphere(2);
  MeshFields fields;
  std::vector<double> vq(m.n_vertices()), fh(m.n_faces());
  for (size_t i = 0; i < vq.size(); ++i) vq[i] = 0.1 * i;
  for (size_t i = 0; i < fh.size(); ++i) fh[i] = -1.0 / (i + 1);
  fields.set_vertex("density", vq);
  fields.set_face("h", fh);
  write_ply(dir + "/s.ply", m, fields);

  MeshFields back;
  const Mesh r = read_mesh(dir + "/s.ply", &back);
  REQUIRE(r.n_vertices() == m.n_vertices());
  REQUIRE(r.n_faces() == m.n_faces());
  for (auto v : m.vertices()) CHECK(r.point(VertexHandle(v.idx())) == m.point(v));
  REQUIRE(back.find_vertex("density"));
  REQUIRE(back.find_face("h"));
  CHECK(back.find_vertex("density")->values == vq);
  CHECK(back.find_face("h")->values == fh);
  CHECK(face_matrix(r) == face_matrix(m));
}

TEST_CASE("io: reads OFF, OBJ, ascii PLY and binary/ascii STL of the same tetrahedron", "[io]") {
  const std::string dir = test::scratch_dir("formats");
  const auto off = write_file(dir, "t.off", kTetraOff);
  const auto obj =
      write_file(dir, "t.obj",
                 "# tetra\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1/1 2/2 4/4\n"
                 "f -4 -1 -2\nf 2 3 4\n");
  const auto ply = write_file(dir, "t.ply",
                              "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
                              "property float y\nproperty float z\nelement face 4\n"
                              "property list uchar int vertex_indices\nend_header\n"
                              "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  std::string stl = "solid t\n";
  const double P[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int T[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (auto& t : T) {
    stl += "facet normal 0 0 0\nouter loop\n";
    for (int k = 0; k < 3; ++k)
      stl += "vertex " + std::to_string(P[t[k]][0]) + " " + std::to_string(P[t[k]][1]) + " " +
             std::to_string(P[t[k]][2]) + "\n";
    stl += "endloop\nendfacet\n";
  }
  stl += "endsolid t\n";
  const auto stla = write_file(dir, "t.stl", stl);
  for (const auto& path : {off, obj, ply, stla}) {
    INFO(path);
    const Mesh m = read_mesh(path);
    CHECK(m.n_vertices() == 4);
    CHECK(m.n_faces() == 4);
    const TopologyInfo t = topology(m);
    CHECK(t.genus == 0);
    CHECK(t.boundary_loops == 0);
  }
}

TEST_CASE("io: rejects bad files with a message naming the file", "[io]") {
  const std::string dir = test::scratch_dir("bad");
  auto expect_invalid = [](const std::string& path, const std::string& fragment) {
    INFO(path);
    try {
      read_mesh(path);
      FAIL("no exception");
    } catch (const InvalidInputError& e) {
      const std::string msg = e.what();
      CHECK(msg.find(path) != std::string::npos);
      CHECK(msg.find(fragment) != std::string::npos);
      CHECK(msg.find('\n') == std::string::npos);
    }
  };
  expect_invalid(write_file(dir, "empty.off", ""), "empty");
  expect_invalid(write_file(dir, "trunc.off", std::string(kTetraOff).substr(0, 60)), "truncated");
  expect_invalid(write_file(dir, "nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n"), "NaN");
  expect_invalid(write_file(dir, "idx.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"),
                 "vertex 7");
  // Three triangles on one edge.
  expect_invalid(
      write_file(dir, "nm.off",
                 "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n"),
      "non-manifold edge");
  // Two triangles touching at one vertex only (bow tie).
  expect_invalid(write_file(dir, "bowtie.off",
                            "OFF\n5 2 0\n0 0 0\n1 0 0\n0 1 0\n-1 0 0\n0 -1 0\n3 0 1 2\n3 0 3 4\n"),
                 "non-manifold vertex");
  expect_invalid(
      write_file(dir, "flip.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n3 1 2 3\n"),
      "inconsistently oriented");
  expect_invalid(write_file(dir, "degen.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n"),
                 "zero area");
  expect_invalid(write_file(dir, "x.xyz", "1 2 3\n"), "unknown mesh format");
  expect_invalid(dir + "/missing.off", "cannot open");

  // Binary PLY cut in the middle of the face list.
  const Mesh m = icosphere(1);
  write_ply(dir + "/full.ply", m);
  std::ifstream in(dir + "/full.ply", std::ios::binary);
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  expect_invalid(write_file(dir, "cut.ply", data.substr(0, data.size() - 30)), "truncated");
}

TEST_CASE("io: a bow-tie vertex inside one component is non-manifold", "[io]") {
  // Two fans around vertex 0, also joined through vertex 5 elsewhere.
  const std::string dir = test::scratch_dir("bowtie2");
  const std::string off =
      "OFF\n6 4 0\n0 0 0\n1 0 0\n1 1 0\n-1 0 0\n-1 -1 0\n0 3 0\n"
      "3 0 1 2\n3 0 3 4\n3 1 5 2\n3 5 4 3\n";
  try {
    read_mesh(write_file(dir, "b.off", off));
    FAIL("no exception");
  } catch (const TopologyError& e) {
    CHECK(std::string(e.what()).find("non-manifold vertex") != std::string::npos);
  }
}

TEST_CASE("io: real CGAL meshes load with their counts", "[io]") {
  const Mesh cow = read_mesh(test::mesh_path("cow"));
  CHECK(cow.n_vertices() == 2904);
  CHECK(cow.n_faces() == 5804);
  const Mesh armadillo = read_mesh(test::mesh_path("armadillo"));
  CHECK(armadillo.n_vertices() == 26002);
}
