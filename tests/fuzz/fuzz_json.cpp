// The JSON files a stage reads: --params (through StageApp, as every stage binds its options),
// landmarks (against a fixed icosphere) and a class map. Each reader sees every input.
#include <vector>

#include "cli/stage_app.h"
#include "eval/cluster.h"
#include "fuzz_input.h"
#include "mesh/primitives.h"
#include "param/parameterize.h"
#include "recon/dirac.h"
#include "remesh/remesh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace bonnet;
  const std::string path = fuzz::write_input(data, size, "input.json");

  // --params: the options of two stages (enums, integers, doubles) and a string.
  DiracOptions dirac;
  RemeshOptions remesh;
  std::string name;
  StageApp app("fuzz", "the --params reader");
  app.options(dirac);
  app.options(remesh);
  app.param("--name", name, "a string parameter");
  std::string params = path;
  std::vector<std::string> args = {"bonnet-fuzz", "--params", params, "--print-params", "--quiet"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  try {
    const int rc = app.run(static_cast<int>(argv.size()), argv.data(), [](StageRun&) {});
    // --print-params ends before the body: 0 (printed), 2 (a bad params file) or 3 (an unknown
    // option value, such as an enum name), with one line.
    if (rc != kExitOk && rc != kExitUsage && rc != kExitInvalidInput)
      fuzz::finding("--params returned exit code " + std::to_string(rc));
  } catch (const std::exception& e) {
    fuzz::finding(std::string("--params threw: ") + e.what());
  }

  static const Mesh sphere = icosphere(2);
  fuzz::expect_clean_rejection(path, [&] { read_landmarks(path, sphere); });
  fuzz::expect_clean_rejection(path, [&] { read_class_map(path); });
  return 0;
}
