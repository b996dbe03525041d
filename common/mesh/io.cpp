#include "mesh/io.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <unordered_map>

#include "core/errors.h"
#include "core/files.h"
#include "core/version.h"
#include "mesh/io_formats.h"

namespace bonnet {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw InvalidInputError(file_message(path, what));
}

std::string lower_extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext;
}

std::string read_whole_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InvalidInputError(file_message(path, "cannot open for reading (missing or unreadable)"));
  std::ostringstream ss;
  ss << in.rdbuf();
  std::string data = ss.str();
  if (data.empty()) fail(path, "file is empty");
  return data;
}

// Splits a polygon into a triangle fan, checking indices.
void add_polygon(const std::string& path, PolygonSoup& soup, const std::vector<long>& poly,
                 size_t n_points, std::vector<size_t>* fan_sizes = nullptr) {
  if (poly.size() < 3) fail(path, "face with " + std::to_string(poly.size()) + " vertices");
  for (long i : poly)
    if (i < 0 || static_cast<size_t>(i) >= n_points)
      fail(path, "face refers to vertex " + std::to_string(i) + " but there are " +
                     std::to_string(n_points) + " vertices");
  for (size_t k = 1; k + 1 < poly.size(); ++k)
    soup.triangles.push_back(
        {static_cast<int>(poly[0]), static_cast<int>(poly[k]), static_cast<int>(poly[k + 1])});
  if (fan_sizes) fan_sizes->push_back(poly.size() - 2);
}

// Refuses a claimed element count beyond kMaxMeshElements or beyond what `bytes` can hold at
// `min_bytes` each, before anything of that size is allocated.
void check_count(const std::string& path, const std::string& what, size_t count, size_t bytes,
                 size_t min_bytes) {
  if (count > kMaxMeshElements)
    fail(path, "claims " + std::to_string(count) + " " + what + " (more than the bound of " +
                   std::to_string(kMaxMeshElements) + ")");
  if (min_bytes > 0 && count > bytes / min_bytes)
    fail(path, "claims " + std::to_string(count) + " " + what + " but holds " +
                   std::to_string(bytes) + " bytes (truncated or a corrupt header)");
}

// A vertex index stored as a number of any PLY type: the integer it holds (add_polygon checks
// its range and names it), or -1 when it holds none or is too large to convert.
long index_value(double v) {
  if (!(v >= 0 && v < 0x1p53) || v != std::floor(v)) return -1;
  return static_cast<long>(v);
}

// ---- OFF -------------------------------------------------------------------------------

// Tokenizer over whitespace that skips '#' comments and tracks line numbers.
class Tokens {
 public:
  explicit Tokens(const std::string& text) : text_(text) {}
  bool next(std::string& tok) {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '#') {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        if (c == '\n') ++line_;
        ++pos_;
      } else {
        break;
      }
    }
    if (pos_ >= text_.size()) return false;
    const size_t start = pos_;
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    tok.assign(text_, start, pos_ - start);
    return true;
  }
  int line() const { return line_; }
  // Skips to the end of the current line (for per-face colors after the indices).
  void skip_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }

 private:
  const std::string& text_;
  size_t pos_ = 0;
  int line_ = 1;
};

double parse_double(const std::string& path, const std::string& tok, int line) {
  char* end = nullptr;
  const double v = std::strtod(tok.c_str(), &end);
  if (end == tok.c_str() || *end != '\0')
    fail(path, "line " + std::to_string(line) + ": expected a number, found '" + tok + "'");
  return v;
}

long parse_long(const std::string& path, const std::string& tok, int line) {
  char* end = nullptr;
  const long v = std::strtol(tok.c_str(), &end, 10);
  if (end == tok.c_str() || *end != '\0')
    fail(path, "line " + std::to_string(line) + ": expected an integer, found '" + tok + "'");
  return v;
}

PolygonSoup read_off(const std::string& path, const std::string& text) {
  Tokens toks(text);
  std::string tok;
  if (!toks.next(tok)) fail(path, "file is empty");
  // Header keyword [ST][C][N][4][n]OFF, or counts only. Texture coordinates, colours and
  // normals follow a vertex's x y z on its line and are skipped; homogeneous (4OFF),
  // n-dimensional (nOFF) and binary OFF are refused.
  long nv, nf;
  std::string t1 = tok;
  if (t1.size() >= 3 && t1.compare(t1.size() - 3, 3, "OFF") == 0) {
    std::string prefix = t1.substr(0, t1.size() - 3);
    for (const char* part : {"ST", "C", "N"})
      if (prefix.compare(0, std::strlen(part), part) == 0) prefix.erase(0, std::strlen(part));
    if (!prefix.empty() && prefix[0] == '4')
      fail(path, "'" + t1 + "': homogeneous coordinates (4OFF) are not supported");
    if (!prefix.empty() && prefix[0] == 'n')
      fail(path, "'" + t1 + "': n-dimensional OFF (nOFF) is not supported");
    if (!prefix.empty()) fail(path, "unknown OFF variant '" + t1 + "'");
    if (!toks.next(tok)) fail(path, "truncated header");
    if (tok == "BINARY") fail(path, "binary OFF is not supported");
    t1 = tok;
  }
  nv = parse_long(path, t1, toks.line());
  if (!toks.next(tok)) fail(path, "truncated header");
  nf = parse_long(path, tok, toks.line());
  if (!toks.next(tok)) fail(path, "truncated header");  // edge count, unused
  if (nv < 0 || nf < 0) fail(path, "negative element counts in header");
  if (nv == 0 || nf == 0) fail(path, "no vertices or no faces");
  // An ASCII vertex is at least "0 0 0\n", a face "3 0 1 2\n".
  check_count(path, "vertices", static_cast<size_t>(nv), text.size() + 1, 6);
  check_count(path, "faces", static_cast<size_t>(nf), text.size() + 1, 8);

  PolygonSoup soup;
  soup.points.resize(nv);
  for (long i = 0; i < nv; ++i) {
    for (int k = 0; k < 3; ++k) {
      if (!toks.next(tok))
        fail(path,
             "truncated: read " + std::to_string(i) + " of " + std::to_string(nv) + " vertices");
      soup.points[i][k] = parse_double(path, tok, toks.line());
    }
    // OFF vertex lines may carry colors; the face section starts on the next line.
    toks.skip_line();
  }
  std::vector<long> poly;
  for (long i = 0; i < nf; ++i) {
    if (!toks.next(tok))
      fail(path, "truncated: read " + std::to_string(i) + " of " + std::to_string(nf) + " faces");
    const long n = parse_long(path, tok, toks.line());
    if (n < 0 || n > 1 << 20) fail(path, "line " + std::to_string(toks.line()) + ": bad face size");
    poly.resize(n);
    for (long k = 0; k < n; ++k) {
      if (!toks.next(tok))
        fail(path, "truncated: read " + std::to_string(i) + " of " + std::to_string(nf) + " faces");
      poly[k] = parse_long(path, tok, toks.line());
    }
    toks.skip_line();
    add_polygon(path, soup, poly, soup.points.size());
  }
  return soup;
}

// ---- OBJ -------------------------------------------------------------------------------

PolygonSoup read_obj(const std::string& path, const std::string& text) {
  PolygonSoup soup;
  std::istringstream in(text);
  std::string line;
  std::vector<std::vector<long>> polys;
  std::vector<long> poly;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    std::istringstream ls(line);
    std::string key;
    if (!(ls >> key)) continue;
    if (key == "v") {
      std::string a, b, c;
      if (!(ls >> a >> b >> c)) fail(path, "line " + std::to_string(lineno) + ": short vertex");
      soup.points.push_back({parse_double(path, a, lineno), parse_double(path, b, lineno),
                             parse_double(path, c, lineno)});
    } else if (key == "f") {
      poly.clear();
      std::string ref;
      while (ls >> ref) {
        const long idx = parse_long(path, ref.substr(0, ref.find('/')), lineno);
        if (idx == 0) fail(path, "line " + std::to_string(lineno) + ": vertex index 0");
        // Negative indices count back from the vertices read so far.
        poly.push_back(idx > 0 ? idx - 1 : static_cast<long>(soup.points.size()) + idx);
      }
      polys.push_back(poly);
    }
  }
  if (soup.points.empty() || polys.empty()) fail(path, "no vertices or no faces");
  for (const auto& p : polys) add_polygon(path, soup, p, soup.points.size());
  return soup;
}

// ---- STL -------------------------------------------------------------------------------

// STL stores each triangle's corners; corners with bit-identical coordinates are welded.
class Welder {
 public:
  explicit Welder(PolygonSoup& soup) : soup_(soup) {}
  int index(const Eigen::Vector3d& p) {
    std::string key(reinterpret_cast<const char*>(p.data()), 3 * sizeof(double));
    auto [it, inserted] = map_.emplace(std::move(key), static_cast<int>(soup_.points.size()));
    if (inserted) soup_.points.push_back(p);
    return it->second;
  }

 private:
  PolygonSoup& soup_;
  std::unordered_map<std::string, int> map_;
};

PolygonSoup read_stl(const std::string& path, const std::string& data) {
  PolygonSoup soup;
  Welder weld(soup);
  const bool looks_binary = data.size() >= 84 && [&] {
    uint32_t n;
    std::memcpy(&n, data.data() + 80, 4);
    return data.size() == 84 + 50ull * n;
  }();
  if (looks_binary) {
    uint32_t n;
    std::memcpy(&n, data.data() + 80, 4);
    if (n == 0) fail(path, "no faces");
    for (uint32_t t = 0; t < n; ++t) {
      const char* rec = data.data() + 84 + 50ull * t + 12;  // skip the normal
      std::array<int, 3> tri;
      for (int k = 0; k < 3; ++k) {
        float xyz[3];
        std::memcpy(xyz, rec + 12 * k, 12);
        tri[k] = weld.index({xyz[0], xyz[1], xyz[2]});
      }
      soup.triangles.push_back(tri);
    }
    return soup;
  }
  if (data.compare(0, 5, "solid") != 0)
    fail(path, "neither ascii STL (no 'solid') nor binary STL (size does not match count)");
  std::istringstream in(data);
  std::string tok;
  std::vector<int> corners;
  bool closed = false;
  while (in >> tok) {
    if (tok == "vertex") {
      std::string a, b, c;
      if (!(in >> a >> b >> c)) fail(path, "truncated vertex");
      corners.push_back(weld.index(
          {parse_double(path, a, 0), parse_double(path, b, 0), parse_double(path, c, 0)}));
    } else if (tok == "endloop") {
      if (corners.size() != 3)
        fail(path, "facet with " + std::to_string(corners.size()) + " corners");
      soup.triangles.push_back({corners[0], corners[1], corners[2]});
      corners.clear();
    } else if (tok == "endsolid") {
      closed = true;
    }
  }
  if (!corners.empty() || !closed) fail(path, "truncated: no 'endsolid'");
  if (soup.triangles.empty()) fail(path, "no faces");
  return soup;
}

// ---- PLY -------------------------------------------------------------------------------

enum class PlyType { i8, u8, i16, u16, i32, u32, f32, f64 };

PlyType ply_type(const std::string& path, const std::string& name) {
  static const std::map<std::string, PlyType> types = {
      {"char", PlyType::i8},    {"int8", PlyType::i8},     {"uchar", PlyType::u8},
      {"uint8", PlyType::u8},   {"short", PlyType::i16},   {"int16", PlyType::i16},
      {"ushort", PlyType::u16}, {"uint16", PlyType::u16},  {"int", PlyType::i32},
      {"int32", PlyType::i32},  {"uint", PlyType::u32},    {"uint32", PlyType::u32},
      {"float", PlyType::f32},  {"float32", PlyType::f32}, {"double", PlyType::f64},
      {"float64", PlyType::f64}};
  auto it = types.find(name);
  if (it == types.end()) fail(path, "unknown PLY property type '" + name + "'");
  return it->second;
}

size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::i8:
    case PlyType::u8:
      return 1;
    case PlyType::i16:
    case PlyType::u16:
      return 2;
    case PlyType::i32:
    case PlyType::u32:
    case PlyType::f32:
      return 4;
    case PlyType::f64:
      return 8;
  }
  return 0;
}

struct PlyProperty {
  std::string name;
  PlyType type;
  bool is_list = false;
  PlyType count_type = PlyType::u8;
};

struct PlyElement {
  std::string name;
  size_t count = 0;
  std::vector<PlyProperty> props;
};

// Reads PLY values from the body in ascii or binary (either endianness).
class PlyBody {
 public:
  PlyBody(const std::string& path, const std::string& data, size_t start, int format)
      : path_(path), data_(data), pos_(start), format_(format) {}

  /// The next value, of element `i` of `e` (named in the message when the body ends early).
  double read(PlyType t, const PlyElement& e, size_t i) {
    if (format_ == 0) return read_ascii(e, i);
    const size_t n = ply_size(t);
    if (pos_ + n > data_.size()) truncated(e, i);
    unsigned char buf[8];
    std::memcpy(buf, data_.data() + pos_, n);
    pos_ += n;
    const bool swap = (format_ == 2) != big_endian_host();
    if (swap) std::reverse(buf, buf + n);
    switch (t) {
      case PlyType::i8:
        return static_cast<int8_t>(buf[0]);
      case PlyType::u8:
        return buf[0];
      case PlyType::i16:
        return get<int16_t>(buf);
      case PlyType::u16:
        return get<uint16_t>(buf);
      case PlyType::i32:
        return get<int32_t>(buf);
      case PlyType::u32:
        return get<uint32_t>(buf);
      case PlyType::f32:
        return get<float>(buf);
      case PlyType::f64:
        return get<double>(buf);
    }
    return 0;
  }

 private:
  template <class T>
  static double get(const unsigned char* buf) {
    T v;
    std::memcpy(&v, buf, sizeof(T));
    return static_cast<double>(v);
  }
  static bool big_endian_host() {
    const uint16_t one = 1;
    unsigned char c;
    std::memcpy(&c, &one, 1);
    return c == 0;
  }
  [[noreturn]] void truncated(const PlyElement& e, size_t i) const {
    fail(path_, "truncated while reading " + e.name + " " + std::to_string(i) + " of " +
                    std::to_string(e.count));
  }
  double read_ascii(const PlyElement& e, size_t i) {
    while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
    if (pos_ >= data_.size()) truncated(e, i);
    const size_t start = pos_;
    while (pos_ < data_.size() && !std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
    return parse_double(path_, data_.substr(start, pos_ - start), 0);
  }

  const std::string& path_;
  const std::string& data_;
  size_t pos_;
  int format_;  // 0 ascii, 1 binary little endian, 2 binary big endian
};

PolygonSoup read_ply(const std::string& path, const std::string& data) {
  if (data.compare(0, 3, "ply") != 0) fail(path, "missing 'ply' magic");
  const size_t end_header = data.find("end_header");
  if (end_header == std::string::npos) fail(path, "truncated header (no end_header)");
  size_t body = data.find('\n', end_header);
  if (body == std::string::npos) fail(path, "truncated header");
  ++body;

  std::istringstream header(data.substr(0, end_header));
  std::string line;
  int format = -1;
  std::vector<PlyElement> elements;
  while (std::getline(header, line)) {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "format") {
      std::string f;
      ls >> f;
      if (f == "ascii")
        format = 0;
      else if (f == "binary_little_endian")
        format = 1;
      else if (f == "binary_big_endian")
        format = 2;
      else
        fail(path, "unknown PLY format '" + f + "'");
    } else if (key == "element") {
      PlyElement e;
      long count = -1;
      ls >> e.name >> count;
      if (count < 0) fail(path, "bad element count for '" + e.name + "'");
      e.count = count;
      elements.push_back(e);
    } else if (key == "property") {
      if (elements.empty()) fail(path, "property before any element");
      PlyProperty p;
      std::string t;
      ls >> t;
      if (t == "list") {
        std::string ct, it;
        ls >> ct >> it >> p.name;
        p.is_list = true;
        p.count_type = ply_type(path, ct);
        p.type = ply_type(path, it);
      } else {
        p.type = ply_type(path, t);
        ls >> p.name;
      }
      elements.back().props.push_back(p);
    }
  }
  if (format < 0) fail(path, "missing format line");

  // Every element's count against the body's bytes, before anything is allocated.
  const size_t body_bytes = data.size() - body + (format == 0 ? 1 : 0);
  size_t least = 0;
  for (const PlyElement& e : elements) {
    if (e.props.empty() && e.count > 0) fail(path, "element '" + e.name + "' has no properties");
    size_t each = 0;
    for (const auto& p : e.props)
      each += format == 0 ? 2 : ply_size(p.is_list ? p.count_type : p.type);
    check_count(path, "'" + e.name + "' elements", e.count, body_bytes, each);
    least += e.count * each;
  }
  if (least > body_bytes)
    fail(path, "the header's elements need at least " + std::to_string(least) +
                   " bytes but the body holds " + std::to_string(data.size() - body));

  PolygonSoup soup;
  PlyBody in(path, data, body, format);
  std::vector<size_t> fan_sizes;
  bool have_vertices = false, have_faces = false;
  for (const PlyElement& e : elements) {
    const bool is_vertex = e.name == "vertex";
    const bool is_face = e.name == "face";
    std::vector<int> xyz_slot(e.props.size(), -1);
    std::vector<int> field_slot(e.props.size(), -1);
    int list_slot = -1;
    std::vector<ScalarField> fields;
    for (size_t k = 0; k < e.props.size(); ++k) {
      const auto& p = e.props[k];
      if (is_vertex && !p.is_list && (p.name == "x" || p.name == "y" || p.name == "z")) {
        xyz_slot[k] = p.name[0] - 'x';
      } else if (is_face && p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index")) {
        list_slot = static_cast<int>(k);
      } else if ((is_vertex || is_face) && !p.is_list) {
        field_slot[k] = static_cast<int>(fields.size());
        fields.push_back({p.name, {}});
        fields.back().values.reserve(e.count);
      }
    }
    if ((is_vertex && have_vertices) || (is_face && have_faces))
      fail(path, "two '" + e.name + "' elements");
    if (is_vertex) {
      soup.points.resize(e.count);
      have_vertices = true;
    }
    if (is_face) {
      if (list_slot < 0) fail(path, "face element without vertex_indices");
      have_faces = true;
    }
    std::vector<long> poly;
    for (size_t i = 0; i < e.count; ++i) {
      for (size_t k = 0; k < e.props.size(); ++k) {
        const auto& p = e.props[k];
        if (p.is_list) {
          const double n = in.read(p.count_type, e, i);
          if (!(n >= 0 && n <= (1 << 20)) || n != std::floor(n))
            fail(path, "bad list size in " + e.name + " " + std::to_string(i));
          poly.resize(static_cast<size_t>(n));
          for (auto& v : poly) v = index_value(in.read(p.type, e, i));
          if (static_cast<int>(k) == list_slot)
            add_polygon(path, soup, poly, soup.points.size(), &fan_sizes);
        } else {
          const double v = in.read(p.type, e, i);
          if (xyz_slot[k] >= 0) soup.points[i][xyz_slot[k]] = v;
          if (field_slot[k] >= 0) fields[field_slot[k]].values.push_back(v);
        }
      }
    }
    if (is_vertex) soup.fields.vertex = std::move(fields);
    if (is_face) {
      // Per-polygon values are repeated for each triangle of its fan.
      for (auto& f : fields) {
        std::vector<double> tri_values;
        tri_values.reserve(soup.triangles.size());
        for (size_t i = 0; i < f.values.size(); ++i)
          tri_values.insert(tri_values.end(), fan_sizes[i], f.values[i]);
        f.values = std::move(tri_values);
      }
      soup.fields.face = std::move(fields);
    }
  }
  if (!have_vertices || soup.points.empty()) fail(path, "no vertices");
  if (!have_faces || soup.triangles.empty()) fail(path, "no faces");
  return soup;
}

}  // namespace

const ScalarField* MeshFields::find_vertex(const std::string& name) const {
  for (const auto& f : vertex)
    if (f.name == name) return &f;
  return nullptr;
}

const ScalarField* MeshFields::find_face(const std::string& name) const {
  for (const auto& f : face)
    if (f.name == name) return &f;
  return nullptr;
}

namespace {
void set_field(std::vector<ScalarField>& list, const std::string& name,
               std::vector<double> values) {
  for (auto& f : list)
    if (f.name == name) {
      f.values = std::move(values);
      return;
    }
  list.push_back({name, std::move(values)});
}
}  // namespace

void MeshFields::set_vertex(const std::string& name, std::vector<double> values) {
  set_field(vertex, name, std::move(values));
}

void MeshFields::set_face(const std::string& name, std::vector<double> values) {
  set_field(face, name, std::move(values));
}

PolygonSoup read_polygon_soup(const std::string& path) {
  const std::string ext = lower_extension(path);
  const bool gifti = ext == "gii" || (ext == "gz" && path.size() > 7 &&
                                      lower_extension(path.substr(0, path.size() - 3)) == "gii");
  const std::string data = read_whole_file(path);
  if (ext == "off") return read_off(path, data);
  if (ext == "obj") return read_obj(path, data);
  if (ext == "stl") return read_stl(path, data);
  if (ext == "ply") return read_ply(path, data);
  if (gifti) return read_gifti(path, data);
  // FreeSurfer surfaces have no extension of their own (lh.pial, rh.white): known by magic.
  if (is_freesurfer_surface(data)) return read_freesurfer(path, data);
  fail(path,
       "unknown mesh format (expected .off .obj .ply .stl .gii .gii.gz or a FreeSurfer "
       "surface)");
}

void write_ply(const std::string& path, const Mesh& mesh, const MeshFields& fields) {
  for (const auto& f : fields.vertex)
    if (f.values.size() != mesh.n_vertices())
      throw InvalidInputError("vertex field '" + f.name + "' has " +
                              std::to_string(f.values.size()) + " values for " +
                              std::to_string(mesh.n_vertices()) + " vertices");
  for (const auto& f : fields.face)
    if (f.values.size() != mesh.n_faces())
      throw InvalidInputError("face field '" + f.name + "' has " + std::to_string(f.values.size()) +
                              " values for " + std::to_string(mesh.n_faces()) + " faces");
  if (mesh.has_vertex_status() && mesh.n_vertices() > 0)
    for (auto v : mesh.all_vertices())
      if (mesh.status(v).deleted()) throw Error("write_ply: mesh needs garbage_collection()");

  std::ostringstream h;
  h << "ply\nformat binary_little_endian 1.0\ncomment written by bonnet " << kVersion << "\n"
    << "element vertex " << mesh.n_vertices() << "\n"
    << "property double x\nproperty double y\nproperty double z\n";
  for (const auto& f : fields.vertex) h << "property double " << f.name << "\n";
  h << "element face " << mesh.n_faces() << "\nproperty list uchar int vertex_indices\n";
  for (const auto& f : fields.face) h << "property double " << f.name << "\n";
  h << "end_header\n";

  std::string out = h.str();
  auto put = [&out](const void* p, size_t n) { out.append(static_cast<const char*>(p), n); };
  for (auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    put(p.data(), 3 * sizeof(double));
    for (const auto& f : fields.vertex) put(&f.values[v.idx()], sizeof(double));
  }
  for (auto f : mesh.faces()) {
    const unsigned char three = 3;
    put(&three, 1);
    for (auto v : mesh.fv_range(f)) {
      const int32_t i = v.idx();
      put(&i, 4);
    }
    for (const auto& fld : fields.face) put(&fld.values[f.idx()], sizeof(double));
  }
  write_file(path, out);
}

}  // namespace bonnet
