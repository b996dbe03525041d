#include <catch2/catch.hpp>

#include <fstream>

#include "../helpers.h"
#include "io/sha256.h"

using namespace bonnet;

TEST_CASE("sha256: FIPS 180-4 test vectors", "[io]") {
  CHECK(sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  CHECK(sha256_hex(std::string(1000000, 'a')) ==
        "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST_CASE("sha256: file hash equals string hash", "[io]") {
  const std::string dir = test::scratch_dir("sha");
  std::string text;
  for (int i = 0; i < 100000; ++i) text += static_cast<char>(i * 31);
  std::ofstream(dir + "/f.bin", std::ios::binary) << text;
  CHECK(sha256_file(dir + "/f.bin") == sha256_hex(text));
}
