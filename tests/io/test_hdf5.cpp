#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <hdf5.h>
#include "../helpers.h"
#include "core/errors.h"

#include "io/hdf5.h"
#include "io/sha256.h"

using namespace bonnet;

namespace {
Tensor representation_like() {
  Tensor t;
  t.shape = {320, 2, 32, 32};
  t.data.resize(static_cast<size_t>(t.size()));
  for (size_t i = 0; i < t.data.size(); ++i) t.data[i] = std::sin(0.001f * i);
  return t;
}
void write_sample(const std::string& path) {
  H5File f = H5File::create(path);
  f.write_tensor("representation", representation_like());
  f.set_attribute("representation", "domain", std::string("sphere"));
  f.set_attribute("representation", "level", int64_t{2});
  f.set_attribute("/", "surface_area", 12.5);
  f.write_strings("names", {"cow", "bull", "homer"});
}
}  // namespace

TEST_CASE("hdf5: tensors, attributes and strings round trip", "[io]") {
  const std::string dir = test::scratch_dir("h5");
  write_sample(dir + "/a.h5");
  const H5File f = H5File::open(dir + "/a.h5");
  const Tensor t = f.read_tensor("representation", {-1, 2, 32, 32});
  CHECK(t.shape == std::vector<int64_t>{320, 2, 32, 32});
  CHECK(t.data == representation_like().data);
  CHECK(f.string_attribute("representation", "domain") == "sphere");
  CHECK(f.number_attribute("representation", "level") == 2);
  CHECK(f.number_attribute("/", "surface_area") == 12.5);
  CHECK(f.read_strings("names") == std::vector<std::string>{"cow", "bull", "homer"});
  // Large tensors are compressed: far smaller than 2.6 MB of floats of a smooth signal.
  CHECK(std::filesystem::file_size(dir + "/a.h5") < 320 * 2 * 32 * 32 * 4);
}

TEST_CASE("hdf5: identical content gives identical bytes", "[io]") {
  const std::string dir = test::scratch_dir("h5bytes");
  write_sample(dir + "/a.h5");
  write_sample(dir + "/b.h5");
  CHECK(sha256_file(dir + "/a.h5") == sha256_file(dir + "/b.h5"));
}

TEST_CASE("hdf5: wrong shape, missing data, truncated file and NaN are clear errors", "[io]") {
  const std::string dir = test::scratch_dir("h5bad");
  write_sample(dir + "/a.h5");
  {
    const H5File f = H5File::open(dir + "/a.h5");
    CHECK_THROWS_WITH(f.read_tensor("representation", {320, 2, 16, 16}),
                      Catch::Contains("a.h5") && Catch::Contains("[320, 2, 32, 32]") &&
                          Catch::Contains("expected [320, 2, 16, 16]"));
    CHECK_THROWS_AS(f.read_tensor("nothing"), InvalidInputError);
    CHECK_THROWS_AS(f.string_attribute("/", "nope"), InvalidInputError);
  }
  // Truncated: keep the first half of the bytes.
  std::ifstream in(dir + "/a.h5", std::ios::binary);
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(dir + "/cut.h5", std::ios::binary) << data.substr(0, data.size() / 2);
  CHECK_THROWS_AS(
      [&] {
        const H5File f = H5File::open(dir + "/cut.h5");
        f.read_tensor("representation");
      }(),
      InvalidInputError);
  std::ofstream(dir + "/empty.h5", std::ios::binary) << "";
  CHECK_THROWS_WITH(H5File::open(dir + "/empty.h5"), Catch::Contains("not an HDF5 file"));

  {
    H5File f = H5File::create(dir + "/nan.h5");
    Tensor t;
    t.shape = {2, 2};
    t.data = {1, 2, NAN, 4};
    f.write_tensor("x", t);
  }
  const H5File f = H5File::open(dir + "/nan.h5");
  CHECK_THROWS_WITH(f.read_tensor("x"), Catch::Contains("non-finite"));
  CHECK(f.read_tensor("x", {}, true).data.size() == 4);
}

TEST_CASE(
    "hdf5: a dataset claiming 2^40 values or storing nothing of what it claims, and array "
    "attributes read as one value, are refused",
    "[io]") {
  const std::string dir = test::scratch_dir("h5claims");
  const std::string path = dir + "/claims.h5";
  {
    // A chunked dataset need not store what it claims: the file stays a few KiB.
    const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    const hsize_t dims[2] = {hsize_t{1} << 20, hsize_t{1} << 20}, chunk[2] = {16, 16};
    const hid_t space = H5Screate_simple(2, dims, nullptr);
    const hid_t props = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(props, 2, chunk);
    H5Dclose(H5Dcreate2(file, "representation", H5T_NATIVE_FLOAT, space, H5P_DEFAULT, props,
                        H5P_DEFAULT));
    // Within the bound (2^28 values, 1 GiB) but never written: nothing stored to read.
    const hsize_t within[2] = {hsize_t{1} << 14, hsize_t{1} << 14};
    const hid_t space2 = H5Screate_simple(2, within, nullptr);
    H5Dclose(H5Dcreate2(file, "sparse", H5T_NATIVE_FLOAT, space2, H5P_DEFAULT, props, H5P_DEFAULT));
    H5Sclose(space2);
    // Attributes of ten values where readers expect one (H5Aread would write all ten).
    const hsize_t ten = 10;
    const hid_t list = H5Screate_simple(1, &ten, nullptr);
    const double numbers[10] = {};
    const hid_t a = H5Acreate2(file, "count", H5T_NATIVE_DOUBLE, list, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_DOUBLE, numbers);
    H5Aclose(a);
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, 4);
    const char text[40] = "abcdefghijklmnopqrstuvwxyz0123456789abc";
    const hid_t b = H5Acreate2(file, "name", type, list, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(b, type, text);
    H5Aclose(b);
    H5Tclose(type);
    H5Sclose(list);
    H5Pclose(props);
    H5Sclose(space);
    H5Fclose(file);
  }
  REQUIRE(std::filesystem::file_size(path) < (1u << 20));
  const H5File f = H5File::open(path);
  CHECK_THROWS_WITH(f.read_tensor("representation"),
                    Catch::Contains("claims.h5") && Catch::Contains("more than the bound"));
  CHECK_THROWS_WITH(f.read_tensor("sparse"), Catch::Contains("unwritten or corrupt"));
  CHECK_THROWS_WITH(f.read_rows("sparse", 0, 1 << 13), Catch::Contains("unwritten or corrupt"));
  CHECK_THROWS_WITH(f.number_attribute("/", "count"), Catch::Contains("is not a number"));
  CHECK_THROWS_WITH(f.string_attribute("/", "name"), Catch::Contains("is not a fixed string"));
}
