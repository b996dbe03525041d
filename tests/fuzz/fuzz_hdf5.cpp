// The HDF5 files a stage reads: a representation, a stack (whole and row by row) and latent
// codes. Each reader sees every input, so one corpus covers them all.
#include <algorithm>

#include "eval/cluster.h"
#include "fuzz_input.h"
#include "raster/representation.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace bonnet;
  const std::string path = fuzz::write_input(data, size, "input.h5");
  fuzz::expect_clean_rejection(path, [&] { read_representation(path); });
  fuzz::expect_clean_rejection(path, [&] { read_representation_stack(path); });
  fuzz::expect_clean_rejection(path, [&] {
    StackRows rows(path);
    rows.rows(0, std::min<int64_t>(rows.info().count(), 2));
  });
  fuzz::expect_clean_rejection(path, [&] { read_latent_codes(path); });
  return 0;
}
