#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "../helpers.h"
#include "cli/stage_app.h"
#include "core/errors.h"

using namespace bonnet;

namespace {
struct Args {
  explicit Args(std::vector<std::string> a) : strings(std::move(a)) {
    for (auto& s : strings) ptrs.push_back(s.data());
  }
  int argc() { return static_cast<int>(ptrs.size()); }
  char** argv() { return ptrs.data(); }
  std::vector<std::string> strings;
  std::vector<char*> ptrs;
};

// A stage with two parameters that writes its parameters into its output.
int run_stage(std::vector<std::string> args, int& n, double& t,
              const std::function<void(StageRun&)>& extra = {}) {
  StageApp app("probe", "test stage");
  app.param("--count", n, "a count");
  app.param("--step-length", t, "a length");
  args.insert(args.begin(), "bonnet-probe");
  args.push_back("--quiet");
  Args a(args);
  return app.run(a.argc(), a.argv(), [&](StageRun& run) {
    if (extra) extra(run);
    std::ofstream(run.outputs.stage(run.output)) << n << " " << t;
  });
}
}  // namespace

TEST_CASE("stage app: params file, flags override, manifest records resolved values", "[cli]") {
  const std::string dir = test::scratch_dir("cli");
  std::ofstream(dir + "/p.json") << R"({"count": 7, "step-length": 0.25, "seed": 9})";
  int n = 1;
  double t = 1.0;
  REQUIRE(run_stage({"-o", dir + "/out.txt", "--params", dir + "/p.json", "--count", "3"}, n, t) ==
          0);
  CHECK(n == 3);     // flag wins
  CHECK(t == 0.25);  // from the file
  std::ifstream in(dir + "/out.txt.manifest.json");
  Json j;
  in >> j;
  CHECK(j["params"]["count"] == 3);
  CHECK(j["params"]["step_length"] == 0.25);
  CHECK(j["params"]["seed"] == 9);
  CHECK(j["stage"] == "probe");
  CHECK(j["peak_rss_mib"].get<double>() > 0);
}

TEST_CASE("stage app: exit codes", "[cli]") {
  const std::string dir = test::scratch_dir("cli2");
  int n = 1;
  double t = 1.0;
  CHECK(run_stage({"--help"}, n, t) == kExitOk);
  CHECK(run_stage({}, n, t) == kExitUsage);  // -o is required
  CHECK(run_stage({"-o", dir + "/a", "--count", "x"}, n, t) == kExitUsage);
  std::ofstream(dir + "/bad.json") << R"({"no_such_thing": 1})";
  CHECK(run_stage({"-o", dir + "/a", "--params", dir + "/bad.json"}, n, t) == kExitUsage);
  // An integer parameter takes only an integer in its type's range (1e300 used to be converted,
  // undefined behaviour; 2.5 silently became 2); a number parameter no string.
  for (const char* bad : {R"({"count": 1e300})", R"({"count": 2.5})", R"({"count": 3000000000})",
                          R"({"count": "7"})", R"({"step_length": "short"})"}) {
    std::ofstream(dir + "/range.json") << bad;
    CHECK(run_stage({"-o", dir + "/a", "--params", dir + "/range.json"}, n, t) == kExitUsage);
  }
  std::ofstream(dir + "/whole.json") << R"({"count": -12, "step_length": 3})";
  CHECK(run_stage({"-o", dir + "/w", "--params", dir + "/whole.json"}, n, t) == kExitOk);
  CHECK(n == -12);
  CHECK(t == 3.0);
  CHECK(run_stage({"-o", dir + "/a"}, n, t, [](StageRun&) { throw InvalidInputError("x: bad"); }) ==
        kExitInvalidInput);
  CHECK(run_stage({"-o", dir + "/b"}, n, t,
                  [](StageRun&) { throw SolverError("no convergence"); }) == kExitNumerical);
  // Failed stages leave neither output nor manifest.
  CHECK(!std::filesystem::exists(dir + "/a"));
  CHECK(!std::filesystem::exists(dir + "/a.manifest.json"));
  CHECK(!std::filesystem::exists(dir + "/b"));
}
