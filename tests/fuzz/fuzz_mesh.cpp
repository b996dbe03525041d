// A mesh reader and the topology checks after it (read_mesh), on the file name
// BONNET_FUZZ_FILE_NAME, whose extension picks the reader (a name without one reaches the
// FreeSurfer reader).
#include "fuzz_input.h"
#include "mesh/topology.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = bonnet::fuzz::write_input(data, size, BONNET_FUZZ_FILE_NAME);
  bonnet::fuzz::expect_clean_rejection(path, [&] {
    bonnet::MeshFields fields;
    bonnet::read_mesh(path, &fields);
  });
  return 0;
}
