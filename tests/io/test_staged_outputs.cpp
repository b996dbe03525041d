#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "../helpers.h"
#include "core/errors.h"
#include "io/sha256.h"
#include "io/staged_outputs.h"

using namespace bonnet;
namespace fs = std::filesystem;

TEST_CASE("staged outputs: nothing final appears until commit; manifest last", "[io]") {
  const std::string dir = test::scratch_dir("staged");
  const std::string out = dir + "/sub/x.ply";
  Manifest m;
  m.stage = "test";
  {
    StagedOutputs s;
    const std::string tmp = s.stage(out);
    CHECK(tmp != out);
    std::ofstream(tmp) << "payload";
    CHECK(!fs::exists(out));
    CHECK(!fs::exists(s.manifest_path()));
    s.commit(m);
    CHECK(fs::exists(out));
    CHECK(!fs::exists(tmp));
  }
  REQUIRE(fs::exists(out + ".manifest.json"));
  std::ifstream in(out + ".manifest.json");
  Json j;
  in >> j;
  CHECK(j["stage"] == "test");
  CHECK(j["outputs"][0]["sha256"] == sha256_hex("payload"));
  CHECK(j["outputs"][0]["bytes"] == 7);
}

TEST_CASE("staged outputs: an uncommitted stage leaves no files", "[io]") {
  const std::string dir = test::scratch_dir("staged2");
  std::string tmp;
  {
    StagedOutputs s;
    tmp = s.stage(dir + "/y.h5");
    std::ofstream(tmp) << "partial";
  }
  CHECK(!fs::exists(tmp));
  CHECK(!fs::exists(dir + "/y.h5"));
}

TEST_CASE("staged outputs: an empty or missing output fails the commit", "[io]") {
  const std::string dir = test::scratch_dir("staged3");
  StagedOutputs s;
  s.stage(dir + "/z.ply");
  Manifest m;
  CHECK_THROWS_AS(s.commit(m), IOError);
  CHECK(!fs::exists(dir + "/z.ply.manifest.json"));
}
