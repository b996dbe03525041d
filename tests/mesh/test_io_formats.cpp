// OFF variants, GIFTI (every encoding, both byte orders and indexing orders, .gii.gz) and
// FreeSurfer surfaces: files the tests write from a known mesh read back exactly; bad files
// are refused naming the file.
#include <zlib.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../helpers.h"
#include "core/errors.h"
#include "mesh/io.h"
#include "mesh/primitives.h"
#include "mesh/topology.h"

using namespace bonnet;

namespace {

std::string write_file(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// A closed genus-0 mesh whose coordinates are exact in float32.
Mesh float_exact_sphere() {
  Mesh m = icosphere(2);
  Eigen::MatrixXd V = vertex_matrix(m);
  for (Eigen::Index i = 0; i < V.size(); ++i) V.data()[i] = static_cast<float>(V.data()[i]);
  set_vertex_matrix(m, V);
  return m;
}

void check_same(const Mesh& a, const Mesh& b) {
  REQUIRE(a.n_vertices() == b.n_vertices());
  REQUIRE(a.n_faces() == b.n_faces());
  CHECK(vertex_matrix(a) == vertex_matrix(b));
  CHECK(face_matrix(a) == face_matrix(b));
}

std::string base64(const std::string& in) {
  static const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const uint32_t v = (uint8_t(in[i]) << 16) | (uint8_t(in[i + 1]) << 8) | uint8_t(in[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out += abc[(v >> s) & 63];
  }
  if (i + 1 == in.size()) {
    const uint32_t v = uint8_t(in[i]) << 16;
    out += abc[(v >> 18) & 63];
    out += abc[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == in.size()) {
    const uint32_t v = (uint8_t(in[i]) << 16) | (uint8_t(in[i + 1]) << 8);
    out += abc[(v >> 18) & 63];
    out += abc[(v >> 12) & 63];
    out += abc[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

std::string zlib_compress(const std::string& in) {
  uLongf n = compressBound(in.size());
  std::string out(n, '\0');
  REQUIRE(compress2(reinterpret_cast<Bytef*>(&out[0]), &n,
                    reinterpret_cast<const Bytef*>(in.data()), in.size(), 6) == Z_OK);
  out.resize(n);
  return out;
}

void write_gzip(const std::string& path, const std::string& data) {
  gzFile f = gzopen(path.c_str(), "wb");
  REQUIRE(f);
  gzwrite(f, data.data(), static_cast<unsigned>(data.size()));
  gzclose(f);
}

struct GiftiStyle {
  std::string encoding = "ASCII";  // ASCII | Base64Binary | GZipBase64Binary
  bool big_endian = false;
  bool column_major = false;
};

// Values in the file's byte order and indexing order.
template <class T>
std::string gifti_data(const std::vector<T>& row_major, long rows, const GiftiStyle& s) {
  std::vector<T> v = row_major;
  if (s.column_major)
    for (long i = 0; i < rows; ++i)
      for (long j = 0; j < 3; ++j) v[j * rows + i] = row_major[i * 3 + j];
  if (s.encoding == "ASCII") {
    std::ostringstream o;
    o.precision(9);
    for (const T& x : v) o << x << ' ';
    return o.str();
  }
  std::string bytes(v.size() * sizeof(T), '\0');
  for (size_t k = 0; k < v.size(); ++k) {
    char b[sizeof(T)];
    std::memcpy(b, &v[k], sizeof(T));
    if (s.big_endian) std::reverse(b, b + sizeof(T));
    std::memcpy(&bytes[k * sizeof(T)], b, sizeof(T));
  }
  if (s.encoding == "GZipBase64Binary") bytes = zlib_compress(bytes);
  return base64(bytes);
}

std::string gifti(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const GiftiStyle& s) {
  std::vector<float> p;
  std::vector<int32_t> t;
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    for (int k = 0; k < 3; ++k) p.push_back(static_cast<float>(V(i, k)));
  for (Eigen::Index i = 0; i < F.rows(); ++i)
    for (int k = 0; k < 3; ++k) t.push_back(F(i, k));
  auto array = [&](const std::string& intent, const std::string& type, long rows,
                   const std::string& data) {
    return "<DataArray Intent=\"" + intent + "\" DataType=\"" + type + "\" ArrayIndexingOrder=\"" +
           (s.column_major ? "ColumnMajorOrder" : "RowMajorOrder") +
           "\" Dimensionality=\"2\" Dim0=\"" + std::to_string(rows) + "\" Dim1=\"3\" Encoding=\"" +
           s.encoding + "\" Endian=\"" + (s.big_endian ? "BigEndian" : "LittleEndian") +
           "\" ExternalFileName=\"\" ExternalFileOffset=\"\">\n<MetaData><MD><Name><![CDATA[Note]]>"
           "</Name><Value><![CDATA[<Data> inside CDATA is not data]]></Value></MD></MetaData>\n"
           "<Data>" +
           data + "</Data>\n</DataArray>\n";
  };
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- <DataArray> in a comment -->\n"
         "<GIFTI Version=\"1.0\" NumberOfDataArrays=\"2\">\n" +
         array("NIFTI_INTENT_POINTSET", "NIFTI_TYPE_FLOAT32", V.rows(),
               gifti_data(p, V.rows(), s)) +
         array("NIFTI_INTENT_TRIANGLE", "NIFTI_TYPE_INT32", F.rows(), gifti_data(t, F.rows(), s)) +
         "</GIFTI>\n";
}
std::string gifti(const Mesh& m, const GiftiStyle& s) {
  return gifti(vertex_matrix(m), face_matrix(m), s);
}

void put_be32(std::string& out, uint32_t u) {
  for (int s = 24; s >= 0; s -= 8) out += static_cast<char>((u >> s) & 0xFF);
}

std::string freesurfer(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  std::string out = "\xFF\xFF\xFE";
  out += "created by bonnet tests on today\n\n";
  put_be32(out, static_cast<uint32_t>(V.rows()));
  put_be32(out, static_cast<uint32_t>(F.rows()));
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    for (int k = 0; k < 3; ++k) {
      const float f = static_cast<float>(V(i, k));
      uint32_t u;
      std::memcpy(&u, &f, 4);
      put_be32(out, u);
    }
  for (Eigen::Index i = 0; i < F.rows(); ++i)
    for (int k = 0; k < 3; ++k) put_be32(out, static_cast<uint32_t>(F(i, k)));
  return out;
}
std::string freesurfer(const Mesh& m) {
  return freesurfer(vertex_matrix(m), face_matrix(m));
}

// read_mesh throws InvalidInputError whose message names the file and contains `what`.
void check_refused(const std::string& path, const std::string& what) {
  try {
    read_mesh(path);
    FAIL("accepted " << path);
  } catch (const InvalidInputError& e) {
    const std::string msg = e.what();
    CHECK(msg.find(path) != std::string::npos);
    CHECK(msg.find(what) != std::string::npos);
  }
}

}  // namespace

TEST_CASE("io: OFF variants COFF NOFF CNOFF STOFF with comments; 4OFF nOFF refused", "[io]") {
  const std::string dir = test::scratch_dir("off-variants");
  const std::string v[4] = {"0 0 0", "1 0 0", "0 1 0", "0 0 1"};
  const std::string faces = "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const Mesh plain =
      read_mesh(write_file(dir + "/t.off", "OFF\n4 4 0\n" + v[0] + "\n" + v[1] + "\n" + v[2] +
                                               "\n" + v[3] + "\n" + faces));
  const std::map<std::string, std::string> extras = {{"COFF", " 255 0 0 255"},
                                                     {"NOFF", " 0 0 1"},
                                                     {"CNOFF", " 0 0 1 0.5 0.5 0.5 1"},
                                                     {"STOFF", " 0.25 0.75"},
                                                     {"STCNOFF", " 0 0 1 1 1 1 1 0.5 0.5"}};
  for (const auto& [head, extra] : extras) {
    std::string text = "# a comment\n" + head + "\n# counts\n4 4 0\n";
    for (const auto& p : v) text += p + extra + "  # vertex\n";
    text += faces;
    const Mesh m = read_mesh(write_file(dir + "/" + head + ".off", text));
    INFO(head);
    check_same(m, plain);
  }
  check_refused(write_file(dir + "/h.off", "4OFF\n4 4 0\n0 0 0 1\n"), "4OFF");
  check_refused(write_file(dir + "/n.off", "nOFF\n3\n4 4 0\n"), "nOFF");
  check_refused(write_file(dir + "/x.off", "XOFF\n4 4 0\n"), "unknown OFF variant");
}

TEST_CASE("io: CGAL's COFF meshes read (dino, cactus)", "[io][real]") {
  for (const char* name : {"dino", "cactus"}) {
    const Mesh m = read_mesh(test::mesh_path(name));
    CHECK(m.n_faces() > 1000);
  }
}

TEST_CASE("io: GIFTI in every encoding, byte order and indexing order reads back exactly", "[io]") {
  const std::string dir = test::scratch_dir("gifti");
  const Mesh m = float_exact_sphere();
  int k = 0;
  for (const std::string enc : {"ASCII", "Base64Binary", "GZipBase64Binary"})
    for (const bool big : {false, true})
      for (const bool col : {false, true}) {
        if (enc == "ASCII" && big) continue;  // byte order means nothing in ASCII
        GiftiStyle s{enc, big, col};
        const std::string path = dir + "/s" + std::to_string(k++) + ".gii";
        INFO(enc << " big " << big << " column-major " << col);
        check_same(read_mesh(write_file(path, gifti(m, s))), m);
      }
  const std::string gz = dir + "/lh.pial.gii.gz";
  write_gzip(gz, gifti(m, {"GZipBase64Binary", false, false}));
  check_same(read_mesh(gz), m);
}

TEST_CASE("io: FreeSurfer triangle surfaces read back exactly", "[io]") {
  const std::string dir = test::scratch_dir("freesurfer");
  const Mesh m = float_exact_sphere();
  check_same(read_mesh(write_file(dir + "/lh.pial", freesurfer(m))), m);
  check_same(read_mesh(write_file(dir + "/rh.white", freesurfer(m))), m);
}

TEST_CASE("io: bad GIFTI and FreeSurfer files are refused naming the file", "[io]") {
  const std::string dir = test::scratch_dir("neuro-bad");
  const Mesh m = float_exact_sphere();
  const std::string fs = freesurfer(m);
  check_refused(write_file(dir + "/cut.pial", fs.substr(0, fs.size() - 7)), "truncated");
  std::string wrong = fs;  // a face count larger than the data
  const size_t counts = fs.find("\n\n") + 2;
  wrong[counts + 4] = '\x7f';
  check_refused(write_file(dir + "/count.pial", wrong), "truncated");
  check_refused(write_file(dir + "/quad.white", "\xFF\xFF\xFF" + fs.substr(3)), "quad");

  const std::string g = gifti(m, {});
  check_refused(write_file(dir + "/cut.gii", g.substr(0, g.size() / 2)), "truncated");
  std::string dims = g;  // Dim0 of the points one too many
  const size_t d = dims.find("Dim0=\"") + 6;
  dims.replace(d, dims.find('"', d) - d, std::to_string(m.n_vertices() + 1));
  check_refused(write_file(dir + "/dims.gii", dims), "values for dimensions");
  std::string nan = g;
  const size_t first = nan.find("<Data>", nan.find("</MetaData>")) + 6;
  nan.replace(first, nan.find(' ', first) - first, "nan");
  check_refused(write_file(dir + "/nan.gii", nan), "NaN");
  check_refused(write_file(dir + "/func.gii",
                           "<GIFTI><DataArray Intent=\"NIFTI_INTENT_NONE\" "
                           "DataType=\"NIFTI_TYPE_FLOAT32\" Dimensionality=\"1\" "
                           "Dim0=\"1\" Encoding=\"ASCII\"><Data>1</Data>"
                           "</DataArray></GIFTI>"),
                "POINTSET");
  const std::string b64 = gifti(m, {"Base64Binary", false, false});
  std::string badz = gifti(m, {"GZipBase64Binary", false, false});
  const size_t z = badz.find("<Data>", badz.find("</MetaData>")) + 6;
  badz.replace(z + 8, 8, "AAAAAAAA");  // corrupt the deflate stream
  check_refused(write_file(dir + "/z.gii", badz), "compressed");
  check_refused(write_file(dir + "/b.gii", b64.substr(0, b64.find("</Data>") - 8) +
                                               b64.substr(b64.find("</Data>"))),
                "values for dimensions");
  // Non-manifold: a third triangle on one edge, in each format.
  const Eigen::MatrixXd V = vertex_matrix(m);
  const Eigen::MatrixXi F = face_matrix(m);
  Eigen::MatrixXi F2(F.rows() + 1, 3);
  F2 << F, F(0, 0), F(0, 1), F(5, 2);
  CHECK_THROWS_AS(read_mesh(write_file(dir + "/nm.pial", freesurfer(V, F2))), TopologyError);
  CHECK_THROWS_AS(read_mesh(write_file(dir + "/nm.gii", gifti(V, F2, {}))), TopologyError);
}

TEST_CASE("io: the invalid teeth of the paper's data are refused", "[io][real]") {
  const char* env = std::getenv("BONNET_TEETH");
  const std::string dir = std::string(env ? env : BONNET_TEETH_DIR) + "/bad";
  if (!std::filesystem::is_directory(dir)) {
    WARN("no teeth at " << dir << " (set BONNET_TEETH to the teeth folder): skipped");
    return;
  }
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    INFO(e.path());
    CHECK_THROWS_AS(read_mesh(e.path().string()), TopologyError);
    ++n;
  }
  CHECK(n == 2);
}

TEST_CASE("io: claimed counts beyond the file's bytes or the bound are refused before allocation",
          "[io]") {
  const std::string dir = test::scratch_dir("io-bounds");
  // Each claim would allocate tens of GiB if believed; each file is a few bytes.
  check_refused(write_file(dir + "/huge.off", "OFF\n2147483647 4 0\n0 0 0\n"),
                "claims 2147483647 vertices");
  check_refused(write_file(dir + "/faces.off", "OFF\n4 100000000 0\n0 0 0\n1 0 0\n0 1 0\n"),
                "claims 100000000 faces");
  const std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n"
      "property float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  check_refused(write_file(dir + "/huge.ply", ply + std::string(64, '\0')),
                "claims 4000000000 'vertex' elements");
  const std::string fits =
      "ply\nformat ascii 1.0\nelement vertex 3000\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n0 0 0\n";
  check_refused(write_file(dir + "/short.ply", fits), "holds");
  check_refused(write_file(dir + "/empty-element.ply",
                           "ply\nformat ascii 1.0\nelement junk 1000000000000\nend_header\n"),
                "has no properties");
  // A list count or index stored as a float: NaN and 1e30 are refused, not converted.
  std::string nan_list =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list float float vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n";
  check_refused(write_file(dir + "/nan.ply", nan_list + "nan 0 1 2\n"), "bad list size");
  check_refused(write_file(dir + "/big-index.ply", nan_list + "3 0 1 1e30\n"), "refers to vertex");
  check_refused(write_file(dir + "/two.ply",
                           "ply\nformat ascii 1.0\nelement vertex 1\n"
                           "property float x\nelement vertex 1\n"
                           "property float x\nend_header\n0\n0\n"),
                "two 'vertex' elements");
}

TEST_CASE(
    "io: GIFTI dimensions over the bound, ASCII too short for them, a deflate stream "
    "inflating past them",
    "[io]") {
  const std::string dir = test::scratch_dir("gifti-bounds");
  auto gifti = [](const std::string& dim0, const std::string& encoding, const std::string& data) {
    return "<GIFTI><DataArray Intent=\"NIFTI_INTENT_POINTSET\" DataType=\"NIFTI_TYPE_FLOAT32\" "
           "Dimensionality=\"2\" Dim0=\"" +
           dim0 + "\" Dim1=\"3\" Encoding=\"" + encoding + "\"><Data>" + data +
           "</Data></DataArray><DataArray Intent=\"NIFTI_INTENT_TRIANGLE\" "
           "DataType=\"NIFTI_TYPE_INT32\" Dimensionality=\"2\" Dim0=\"1\" Dim1=\"3\" "
           "Encoding=\"ASCII\"><Data>0 1 2</Data></DataArray></GIFTI>";
  };
  check_refused(write_file(dir + "/dim.gii", gifti("4000000000", "ASCII", "0 0 0")),
                "over the bound");
  check_refused(write_file(dir + "/ascii.gii", gifti("100000000", "ASCII", "0 0 0")),
                "bytes of ASCII data");
  // 8 MiB of zeros deflated to a few KiB, for an array of 3 x 3 float32 (36 bytes).
  const std::string zeros(8 << 20, '\0');
  uLongf len = compressBound(zeros.size());
  std::string packed(len, '\0');
  REQUIRE(compress2(reinterpret_cast<Bytef*>(packed.data()), &len,
                    reinterpret_cast<const Bytef*>(zeros.data()), zeros.size(), 9) == Z_OK);
  packed.resize(len);
  check_refused(write_file(dir + "/bomb.gii", gifti("3", "GZipBase64Binary", base64(packed))),
                "inflates to more than 36 bytes");
}
