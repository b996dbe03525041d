// Cortical surface formats: GIFTI (.gii, .gii.gz) and FreeSurfer binary triangle surfaces
// (lh.pial, rh.white, ...). Both give a polygon soup; read_mesh() checks it like any other.
#include "mesh/io_formats.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <sstream>

#include "core/errors.h"

namespace bonnet {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw InvalidInputError(file_message(path, what));
}

// ---- compression -----------------------------------------------------------------------

// Inflates a zlib or gzip stream (windowBits 15 + 32 detects either header) to at most
// `limit` bytes: a stream that would inflate further is refused as it passes the limit.
std::string inflate_all(const std::string& path, const std::string& in, const std::string& what,
                        size_t limit) {
  z_stream z{};
  if (inflateInit2(&z, 15 + 32) != Z_OK) fail(path, what + ": cannot start zlib");
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z.avail_in = static_cast<uInt>(in.size());
  std::string out;
  char buf[1 << 16];
  int rc = Z_OK;
  while (rc != Z_STREAM_END) {
    z.next_out = reinterpret_cast<Bytef*>(buf);
    z.avail_out = sizeof(buf);
    rc = inflate(&z, Z_NO_FLUSH);
    if (rc != Z_OK && rc != Z_STREAM_END) {
      inflateEnd(&z);
      fail(path, what + ": corrupt or truncated compressed data");
    }
    if (out.size() + (sizeof(buf) - z.avail_out) > limit) {
      inflateEnd(&z);
      fail(path, what + ": inflates to more than " + std::to_string(limit) + " bytes" +
                     (limit == kMaxInflatedBytes ? " (the bound)" : " (what its dimensions hold)"));
    }
    out.append(buf, sizeof(buf) - z.avail_out);
    if (rc == Z_OK && z.avail_in == 0 && z.avail_out != 0) {
      inflateEnd(&z);
      fail(path, what + ": truncated compressed data");
    }
  }
  inflateEnd(&z);
  return out;
}

std::string decode_base64(const std::string& path, const std::string& in) {
  static const std::string alphabet =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve(in.size() * 3 / 4);
  uint32_t acc = 0;
  int bits = 0, pad = 0;
  for (char c : in) {
    if (std::isspace(static_cast<unsigned char>(c))) continue;
    if (c == '=') {
      ++pad;
      continue;
    }
    const size_t v = alphabet.find(c);
    if (v == std::string::npos || pad > 0) fail(path, "GIFTI: invalid base64 data");
    acc = (acc << 6) | static_cast<uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((acc >> bits) & 0xFF));
    }
  }
  return out;
}

// ---- GIFTI -----------------------------------------------------------------------------

struct DataArray {
  std::map<std::string, std::string> attributes;
  std::string data;  // the text between <Data> and </Data>
};

// Finds `needle` from `pos`, skipping comments and CDATA sections (metadata values may hold
// any text). Returns npos when absent.
size_t find_markup(const std::string& xml, const std::string& needle, size_t pos) {
  while (pos < xml.size()) {
    const size_t at = xml.find(needle, pos);
    const size_t cdata = xml.find("<![CDATA[", pos);
    const size_t comment = xml.find("<!--", pos);
    const size_t skip = std::min(cdata, comment);
    if (at == std::string::npos || at < skip) return at;
    const size_t end = xml.find(skip == cdata ? "]]>" : "-->", skip);
    if (end == std::string::npos) return std::string::npos;
    pos = end + 3;
  }
  return std::string::npos;
}

std::map<std::string, std::string> parse_attributes(const std::string& path,
                                                    const std::string& tag) {
  std::map<std::string, std::string> out;
  size_t i = 0;
  while (i < tag.size()) {
    while (i < tag.size() && std::isspace(static_cast<unsigned char>(tag[i]))) ++i;
    const size_t eq = tag.find('=', i);
    if (eq == std::string::npos) break;
    std::string name = tag.substr(i, eq - i);
    while (!name.empty() && std::isspace(static_cast<unsigned char>(name.back()))) name.pop_back();
    size_t q = eq + 1;
    while (q < tag.size() && std::isspace(static_cast<unsigned char>(tag[q]))) ++q;
    if (q >= tag.size() || (tag[q] != '"' && tag[q] != '\''))
      fail(path, "GIFTI: attribute '" + name + "' is not quoted");
    const size_t close = tag.find(tag[q], q + 1);
    if (close == std::string::npos) fail(path, "GIFTI: unterminated attribute '" + name + "'");
    out[name] = tag.substr(q + 1, close - q - 1);
    i = close + 1;
  }
  return out;
}

std::vector<DataArray> gifti_arrays(const std::string& path, const std::string& xml) {
  if (find_markup(xml, "<GIFTI", 0) == std::string::npos)
    fail(path, "not a GIFTI file (no <GIFTI> element)");
  std::vector<DataArray> arrays;
  size_t pos = 0;
  for (;;) {
    const size_t open = find_markup(xml, "<DataArray", pos);
    if (open == std::string::npos) break;
    const size_t tag_end = xml.find('>', open);
    const size_t close = find_markup(xml, "</DataArray>", open);
    if (tag_end == std::string::npos || close == std::string::npos)
      fail(path, "GIFTI: truncated DataArray");
    DataArray a;
    a.attributes = parse_attributes(path, xml.substr(open + 10, tag_end - open - 10));
    const size_t d0 = find_markup(xml, "<Data>", tag_end);
    const size_t d1 = d0 == std::string::npos ? d0 : xml.find("</Data>", d0);
    if (d0 == std::string::npos || d1 == std::string::npos || d1 > close)
      fail(path, "GIFTI: DataArray without <Data>");
    a.data = xml.substr(d0 + 6, d1 - d0 - 6);
    arrays.push_back(std::move(a));
    pos = close + 12;
  }
  return arrays;
}

std::string attribute(const std::string& path, const DataArray& a, const std::string& name,
                      const std::string& fallback = "") {
  const auto it = a.attributes.find(name);
  if (it != a.attributes.end()) return it->second;
  if (!fallback.empty()) return fallback;
  fail(path, "GIFTI: DataArray without attribute " + name);
}

// The values of a DataArray as doubles, checked against its dimensions (rows x columns).
std::vector<double> gifti_values(const std::string& path, const DataArray& a, long rows,
                                 long cols) {
  const std::string intent = attribute(path, a, "Intent", "?");
  const std::string type = attribute(path, a, "DataType");
  const std::string encoding = attribute(path, a, "Encoding");
  const std::string order = attribute(path, a, "ArrayIndexingOrder", "RowMajorOrder");
  const bool big = attribute(path, a, "Endian", "LittleEndian") == "BigEndian";
  // rows and cols are bounded by dimension(): no overflow, and nothing allocated beyond what
  // the encoded text could hold.
  const size_t n = static_cast<size_t>(rows) * static_cast<size_t>(cols);
  if (encoding == "ASCII" && n > a.data.size() / 2 + 1)
    fail(path, "GIFTI " + intent + ": dimensions " + std::to_string(rows) + " x " +
                   std::to_string(cols) + " but only " + std::to_string(a.data.size()) +
                   " bytes of ASCII data");
  std::vector<double> v;
  if (encoding == "ASCII") {
    std::istringstream in(a.data);
    std::string tok;
    while (in >> tok) {
      char* end = nullptr;
      const double x = std::strtod(tok.c_str(), &end);
      if (end == tok.c_str() || *end != '\0')
        fail(path, "GIFTI " + intent + ": expected a number, found '" + tok + "'");
      // The text stands for a value of the array's type.
      v.push_back(type == "NIFTI_TYPE_FLOAT32" ? static_cast<float>(x) : x);
    }
  } else if (encoding == "Base64Binary" || encoding == "GZipBase64Binary") {
    size_t width = 0;
    if (type == "NIFTI_TYPE_FLOAT32" || type == "NIFTI_TYPE_INT32") width = 4;
    if (type == "NIFTI_TYPE_FLOAT64") width = 8;
    if (width == 0) fail(path, "GIFTI " + intent + ": unsupported DataType " + type);
    std::string bytes = decode_base64(path, a.data);
    if (encoding == "GZipBase64Binary")
      bytes = inflate_all(path, bytes, "GIFTI " + intent, n * width);
    v.reserve(n);
    if (bytes.size() != n * width)
      fail(path, "GIFTI " + intent + ": " + std::to_string(bytes.size() / width) +
                     " values for dimensions " + std::to_string(rows) + " x " +
                     std::to_string(cols));
    for (size_t i = 0; i < n; ++i) {
      unsigned char b[8];
      std::memcpy(b, bytes.data() + i * width, width);
      if (big) std::reverse(b, b + width);
      if (type == "NIFTI_TYPE_FLOAT32") {
        float f;
        std::memcpy(&f, b, 4);
        v.push_back(f);
      } else if (type == "NIFTI_TYPE_INT32") {
        int32_t k;
        std::memcpy(&k, b, 4);
        v.push_back(k);
      } else {
        double d;
        std::memcpy(&d, b, 8);
        v.push_back(d);
      }
    }
  } else {
    fail(path, "GIFTI " + intent + ": unsupported Encoding " + encoding +
                   " (ASCII, Base64Binary, GZipBase64Binary)");
  }
  if (v.size() != n)
    fail(path, "GIFTI " + intent + ": " + std::to_string(v.size()) + " values for dimensions " +
                   std::to_string(rows) + " x " + std::to_string(cols));
  if (order == "ColumnMajorOrder") {
    std::vector<double> r(n);
    for (long i = 0; i < rows; ++i)
      for (long j = 0; j < cols; ++j) r[i * cols + j] = v[j * rows + i];
    v.swap(r);
  }
  return v;
}

long dimension(const std::string& path, const DataArray& a, int k) {
  const std::string s = attribute(path, a, "Dim" + std::to_string(k));
  char* end = nullptr;
  const long d = std::strtol(s.c_str(), &end, 10);
  if (end == s.c_str() || *end != '\0' || d <= 0)
    fail(path, "GIFTI: bad Dim" + std::to_string(k) + " '" + s + "'");
  if (static_cast<size_t>(d) > kMaxMeshElements)
    fail(path, "GIFTI: Dim" + std::to_string(k) + " " + s + " is over the bound of " +
                   std::to_string(kMaxMeshElements));
  return d;
}

}  // namespace

PolygonSoup read_gifti(const std::string& path, const std::string& file_data) {
  // .gii.gz: the whole file gzipped.
  const bool gz = file_data.size() >= 2 && static_cast<unsigned char>(file_data[0]) == 0x1f &&
                  static_cast<unsigned char>(file_data[1]) == 0x8b;
  const std::string xml = gz ? inflate_all(path, file_data, "gzip", kMaxInflatedBytes) : file_data;
  const DataArray *points = nullptr, *triangles = nullptr;
  const std::vector<DataArray> arrays = gifti_arrays(path, xml);
  for (const auto& a : arrays) {
    const std::string intent = attribute(path, a, "Intent", "?");
    if (intent == "NIFTI_INTENT_POINTSET" && !points) points = &a;
    if (intent == "NIFTI_INTENT_TRIANGLE" && !triangles) triangles = &a;
  }
  if (!points || !triangles)
    fail(path,
         "GIFTI: needs a NIFTI_INTENT_POINTSET and a NIFTI_INTENT_TRIANGLE array (a "
         "surface, not a functional or label file)");
  for (const DataArray* a : {points, triangles})
    if (attribute(path, *a, "Dimensionality") != "2" || dimension(path, *a, 1) != 3)
      fail(path, "GIFTI " + attribute(path, *a, "Intent") + ": expected dimensions N x 3");
  const long nv = dimension(path, *points, 0), nf = dimension(path, *triangles, 0);
  const std::vector<double> p = gifti_values(path, *points, nv, 3);
  const std::vector<double> t = gifti_values(path, *triangles, nf, 3);
  PolygonSoup soup;
  soup.points.resize(nv);
  for (long i = 0; i < nv; ++i) soup.points[i] = {p[3 * i], p[3 * i + 1], p[3 * i + 2]};
  soup.triangles.resize(nf);
  for (long f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const double idx = t[3 * f + k];
      if (!(idx >= 0 && idx < static_cast<double>(nv)) || idx != std::floor(idx))
        fail(path, "GIFTI: triangle " + std::to_string(f) + " refers to vertex " +
                       std::to_string(idx) + " but there are " + std::to_string(nv) + " vertices");
      soup.triangles[f][k] = static_cast<int>(idx);
    }
  return soup;
}

bool is_freesurfer_surface(const std::string& data) {
  return data.size() >= 3 && static_cast<unsigned char>(data[0]) == 0xFF &&
         static_cast<unsigned char>(data[1]) == 0xFF &&
         (static_cast<unsigned char>(data[2]) == 0xFE ||
          static_cast<unsigned char>(data[2]) == 0xFF ||
          static_cast<unsigned char>(data[2]) == 0xFD);
}

PolygonSoup read_freesurfer(const std::string& path, const std::string& data) {
  // Triangle format: magic FF FF FE, a comment ended by two newlines, then big-endian int32
  // vertex and face counts, float32 x y z per vertex, int32 corners per face (tags may follow).
  if (!is_freesurfer_surface(data)) fail(path, "not a FreeSurfer surface (bad magic number)");
  if (static_cast<unsigned char>(data[2]) != 0xFE)
    fail(path, "FreeSurfer quad surfaces are not supported (only the triangle format)");
  const size_t comment_end = data.find("\n\n", 3);
  if (comment_end == std::string::npos) fail(path, "FreeSurfer: truncated header");
  size_t at = comment_end + 2;
  auto be32 = [&](const char* what) {
    if (at + 4 > data.size())
      fail(path, std::string("FreeSurfer: truncated (reading ") + what + ")");
    uint32_t u = 0;
    for (int k = 0; k < 4; ++k) u = (u << 8) | static_cast<unsigned char>(data[at + k]);
    at += 4;
    return u;
  };
  const int32_t nv = static_cast<int32_t>(be32("the vertex count"));
  const int32_t nf = static_cast<int32_t>(be32("the face count"));
  if (nv <= 0 || nf <= 0) fail(path, "FreeSurfer: no vertices or no faces");
  const size_t need = 12ull * static_cast<size_t>(nv) + 12ull * static_cast<size_t>(nf);
  if (data.size() - at < need)
    fail(path, "FreeSurfer: truncated: " + std::to_string(data.size() - at) + " bytes for " +
                   std::to_string(nv) + " vertices and " + std::to_string(nf) + " faces (need " +
                   std::to_string(need) + ")");
  PolygonSoup soup;
  soup.points.resize(nv);
  for (int32_t i = 0; i < nv; ++i)
    for (int k = 0; k < 3; ++k) {
      const uint32_t u = be32("vertices");
      float f;
      std::memcpy(&f, &u, 4);
      soup.points[i][k] = f;
    }
  soup.triangles.resize(nf);
  for (int32_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int32_t idx = static_cast<int32_t>(be32("faces"));
      if (idx < 0 || idx >= nv)
        fail(path, "FreeSurfer: face " + std::to_string(f) + " refers to vertex " +
                       std::to_string(idx) + " but there are " + std::to_string(nv) + " vertices");
      soup.triangles[f][k] = idx;
    }
  return soup;
}

}  // namespace bonnet
