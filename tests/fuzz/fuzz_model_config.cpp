// A model directory's config.json through load_model (the network is built from it before
// the weights are read; here model.pt is absent, so a config that passes ends in a clean
// "cannot load the weights").
#include <sys/stat.h>

#include "fuzz_input.h"
#include "learn/network.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace bonnet;
  static const std::string dir = [] {
    const std::string d = fuzz::scratch_dir() + "/model";
    mkdir(d.c_str(), 0700);
    return d;
  }();
  const ModelFiles files{dir};
  fuzz::write_input(data, size, "model/config.json");
  try {
    VaeConfig config;
    load_model(files, &config);
  } catch (const InvalidInputError& e) {
    const std::string m = e.what();
    if (m.rfind(dir, 0) != 0) fuzz::finding("the message does not name the file: " + m);
    if (m.find('\n') != std::string::npos) fuzz::finding("the message is not one line: " + m);
  } catch (const std::exception& e) {
    fuzz::finding(std::string("an untyped exception escaped load_model: ") + e.what());
  }
  return 0;
}
