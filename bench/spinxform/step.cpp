// The per-step time of Keenan Crane's SpinXForm (2011, BSD-2; not part of Bonnet, compiled
// from a checkout the user provides) on a mesh of ours, the peer of bench/bench_recon.sh's
// per-step figures (issue 35). One step of SpinXForm is what updateDeformation() does: build
// the Dirac eigenvalue problem for the given rho, one inverse iteration, the Poisson problem
// and its solve. rho comes from a file (one value per face, in the OBJ's face order), so the
// step sees the curvature change the Bonnet flow's first step sees on the same mesh.
// usage: spinxform-step MESH.obj RHO.txt STEPS
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

#include "Mesh.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: " << argv[0] << " MESH.obj RHO.txt STEPS\n";
    return 2;
  }
  Mesh mesh;
  mesh.read(argv[1]);
  std::ifstream rho(argv[2]);
  for (size_t f = 0; f < mesh.faces.size(); ++f)
    if (!(rho >> mesh.rho[f])) {
      std::cerr << argv[2] << ": fewer values than the mesh's " << mesh.faces.size()
                << " faces\n";
      return 1;
    }
  const int steps = std::atoi(argv[3]);
  // SpinXForm reports to stdout; keep it for the log and print the figures on stderr.
  double total = 0, first = 0;
  for (int s = 0; s < steps; ++s) {
    const auto t0 = std::chrono::steady_clock::now();
    mesh.updateDeformation();
    const double dt =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (s == 0) first = dt;
    total += dt;
  }
  std::fprintf(stderr, "spinxform: %zu vertices, %zu faces, %d steps, %.3f s per step (first %.3f s)\n",
               mesh.vertices.size(), mesh.faces.size(), steps, total / steps, first);
  return 0;
}
