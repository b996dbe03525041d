#include "io/hdf5.h"

#include <hdf5.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "core/errors.h"

namespace bonnet {

namespace {

// HDF5 prints its error stack by default; we report one line ourselves. Its exit-time cleanup
// is off: after a failed close (a full disk) it would close the same file again and crash;
// every file is closed by its H5File before exit.
struct SilenceHdf5 {
  SilenceHdf5() {
    H5dont_atexit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
};
const SilenceHdf5 silence_hdf5;

class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle(hid_t id, Closer close) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  Closer close_;
};

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define BONNET_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define BONNET_ASAN 1
#endif

// libhdf5 1.10 crashes on some corrupt files (docs/fuzzing.md). While it reads one, a fault
// is reported as that file's problem, one line and exit 3 like any invalid input, instead of
// a bare "Segmentation fault". The handler writes only the line prepared here (nothing else
// is async-signal-safe) and otherwise dies of the signal as before. Off under AddressSanitizer,
// whose own report of the fault is what a sanitizer run is for.
class CrashGuard {
 public:
  explicit CrashGuard(const std::string& path) {
#ifndef BONNET_ASAN
    if (depth_++ > 0) return;
    install();
    const std::string line =
        std::string(program_invocation_short_name) +
        ": error: " + file_message(path, "corrupt HDF5 file (libhdf5 crashed reading it)") + "\n";
    length_ = std::min(line.size(), sizeof(line_));
    std::memcpy(line_, line.data(), length_);
#else
    (void)path;
#endif
  }
  ~CrashGuard() {
#ifndef BONNET_ASAN
    if (--depth_ == 0) length_ = 0;
#endif
  }
  CrashGuard(const CrashGuard&) = delete;
  CrashGuard& operator=(const CrashGuard&) = delete;

 private:
  static void handle(int sig) {
    if (length_ > 0) {
      [[maybe_unused]] const ssize_t n = write(STDERR_FILENO, line_, length_);
      _exit(3);
    }
    signal(sig, SIG_DFL);
    raise(sig);
  }
  static void install() {
    static const bool installed = [] {
      // Its own stack: a fault may be a stack overflow.
      static char stack[1 << 16];
      stack_t ss{};
      ss.ss_sp = stack;
      ss.ss_size = sizeof(stack);
      sigaltstack(&ss, nullptr);
      struct sigaction sa {};
      sa.sa_handler = handle;
      sa.sa_flags = SA_ONSTACK | SA_RESETHAND;
      sigemptyset(&sa.sa_mask);
      for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL}) sigaction(sig, &sa, nullptr);
      return true;
    }();
    (void)installed;
  }
  [[maybe_unused]] static inline int depth_ = 0;  // unused under AddressSanitizer
  static inline char line_[1024];
  static inline volatile sig_atomic_t length_ = 0;
};

hid_t no_time_tracking(hid_t plist) {
  H5Pset_obj_track_times(plist, 0);
  return plist;
}

// Index of the first non-finite value, or v.size().
size_t first_nonfinite(const std::vector<float>& v) {
  return static_cast<size_t>(
      std::find_if(v.begin(), v.end(), [](float x) { return !std::isfinite(x); }) - v.begin());
}

}  // namespace

int64_t Tensor::size() const {
  int64_t n = 1;
  for (auto s : shape) n *= s;
  return n;
}

std::string Tensor::shape_string() const {
  std::ostringstream s;
  s << "[";
  for (size_t i = 0; i < shape.size(); ++i) s << (i ? ", " : "") << shape[i];
  s << "]";
  return s.str();
}

H5File H5File::create(const std::string& path) {
  Handle fcpl(no_time_tracking(H5Pcreate(H5P_FILE_CREATE)), H5Pclose);
  const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), H5P_DEFAULT);
  if (id < 0) throw IOError(file_message(path, "cannot create HDF5 file"));
  return H5File(path, id);
}

H5File H5File::open(const std::string& path) {
  const CrashGuard guard(path);
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw InvalidInputError(file_message(path, "not an HDF5 file (missing, empty or truncated)"));
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw InvalidInputError(file_message(path, "cannot open HDF5 file (truncated?)"));
  return H5File(path, id);
}

H5File::H5File(H5File&& other) noexcept : path_(std::move(other.path_)), id_(other.id_) {
  other.id_ = -1;
}

H5File::~H5File() {
  if (id_ >= 0) H5Fclose(id_);
}

void H5File::close() {
  if (id_ < 0) return;
  const hid_t id = id_;
  id_ = -1;
  const bool flushed = H5Fflush(id, H5F_SCOPE_LOCAL) >= 0;
  if (H5Fclose(id) < 0 || !flushed)
    throw IOError(file_message(path_, "cannot write HDF5 file (disk full or file size limit?)"));
}

bool H5File::has(const std::string& name) const {
  const CrashGuard guard(path_);
  return H5Lexists(id_, name.c_str(), H5P_DEFAULT) > 0;
}

void H5File::write_tensor(const std::string& name, const Tensor& t, bool compress) {
  if (static_cast<int64_t>(t.data.size()) != t.size())
    throw InvalidInputError(
        file_message(path_, "tensor '" + name + "' data does not match shape " + t.shape_string()));
  std::vector<hsize_t> dims(t.shape.begin(), t.shape.end());
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
  Handle dcpl(no_time_tracking(H5Pcreate(H5P_DATASET_CREATE)), H5Pclose);
  if (compress && t.data.size() * sizeof(float) > (64u << 10) && !dims.empty()) {
    // Chunk = one slice along the first axis (one icosphere face, one sample), capped.
    std::vector<hsize_t> chunk = dims;
    chunk[0] = 1;
    H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
    H5Pset_deflate(dcpl.get(), 4);
  }
  Handle ds(H5Dcreate2(id_, name.c_str(), H5T_IEEE_F32LE, space.get(), H5P_DEFAULT, dcpl.get(),
                       H5P_DEFAULT),
            H5Dclose);
  if (!ds.ok() ||
      H5Dwrite(ds.get(), H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, t.data.data()) < 0)
    throw IOError(file_message(path_, "cannot write dataset '" + name + "'"));
}

namespace {
// The longest string of a string list (names are file stems).
constexpr size_t kMaxStringBytes = size_t{1} << 16;

// The claimed size against the stored bytes (kMaxTensorElements' comment in hdf5.h).
void check_stored(const std::string& path, const std::string& name, hid_t ds,
                  const std::vector<int64_t>& shape) {
  double claimed = sizeof(float);
  for (int64_t d : shape) claimed *= static_cast<double>(d);
  const double stored = static_cast<double>(H5Dget_storage_size(ds));
  if (claimed > 1032.0 * stored + (1 << 20))
    throw InvalidInputError(file_message(path, "dataset '" + name + "' claims " +
                                                   std::to_string(claimed / sizeof(float)) +
                                                   " values but stores " + std::to_string(stored) +
                                                   " bytes (unwritten or corrupt)"));
}
}  // namespace

Tensor H5File::read_tensor(const std::string& name, const std::vector<int64_t>& expected,
                           bool allow_nonfinite) const {
  const CrashGuard guard(path_);
  Tensor t;
  t.shape = shape(name);
  Handle ds(H5Dopen2(id_, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!expected.empty()) {
    bool match = expected.size() == t.shape.size();
    for (size_t i = 0; match && i < expected.size(); ++i)
      match = expected[i] < 0 || expected[i] == t.shape[i];
    if (!match) {
      Tensor want;
      want.shape = expected;
      throw InvalidInputError(file_message(path_, "dataset '" + name + "' has shape " +
                                                      t.shape_string() + ", expected " +
                                                      want.shape_string() + " (-1 = any)"));
    }
  }
  check_stored(path_, name, ds.get(), t.shape);
  t.data.resize(static_cast<size_t>(t.size()));
  if (H5Dread(ds.get(), H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, t.data.data()) < 0)
    throw InvalidInputError(file_message(path_, "cannot read dataset '" + name + "' (truncated?)"));
  if (!allow_nonfinite) {
    const size_t i = first_nonfinite(t.data);
    if (i < t.data.size())
      throw InvalidInputError(file_message(
          path_,
          "dataset '" + name + "' has a non-finite value at flat index " + std::to_string(i)));
  }
  return t;
}

void H5File::create_rows(const std::string& name, int64_t count, const std::vector<int64_t>& row) {
  std::vector<hsize_t> dims = {static_cast<hsize_t>(count)}, chunk = {1};
  for (int64_t d : row) {
    dims.push_back(static_cast<hsize_t>(d));
    chunk.push_back(static_cast<hsize_t>(d));
  }
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
  Handle dcpl(no_time_tracking(H5Pcreate(H5P_DATASET_CREATE)), H5Pclose);
  H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
  H5Pset_deflate(dcpl.get(), 4);
  Handle ds(H5Dcreate2(id_, name.c_str(), H5T_IEEE_F32LE, space.get(), H5P_DEFAULT, dcpl.get(),
                       H5P_DEFAULT),
            H5Dclose);
  if (!ds.ok()) throw IOError(file_message(path_, "cannot create dataset '" + name + "'"));
}

void H5File::write_row(const std::string& name, int64_t index, const Tensor& row) {
  const std::vector<int64_t> full = shape(name);
  int64_t per = 1;
  for (size_t i = 1; i < full.size(); ++i) per *= full[i];
  if (full.empty() || index < 0 || index >= full[0] || static_cast<int64_t>(row.data.size()) != per)
    throw InvalidInputError(file_message(path_, "row " + std::to_string(index) + " of " +
                                                    std::to_string(row.data.size()) +
                                                    " values does not fit '" + name + "'"));
  Handle ds(H5Dopen2(id_, name.c_str(), H5P_DEFAULT), H5Dclose);
  Handle space(H5Dget_space(ds.get()), H5Sclose);
  std::vector<hsize_t> start(full.size(), 0), count(full.begin(), full.end());
  start[0] = static_cast<hsize_t>(index);
  count[0] = 1;
  Handle mem(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose);
  if (H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                          nullptr) < 0 ||
      H5Dwrite(ds.get(), H5T_NATIVE_FLOAT, mem.get(), space.get(), H5P_DEFAULT, row.data.data()) <
          0)
    throw IOError(file_message(path_, "cannot write dataset '" + name + "'"));
}

std::vector<int64_t> H5File::shape(const std::string& name) const {
  const CrashGuard guard(path_);
  if (!has(name)) throw InvalidInputError(file_message(path_, "no dataset '" + name + "'"));
  Handle ds(H5Dopen2(id_, name.c_str(), H5P_DEFAULT), H5Dclose);
  Handle space(H5Dget_space(ds.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) throw InvalidInputError(file_message(path_, "bad dataspace for '" + name + "'"));
  std::vector<hsize_t> dims(rank);
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  // The product, checked as it grows so that it cannot overflow.
  double elements = 1;
  for (hsize_t d : dims) elements *= static_cast<double>(d);
  if (elements > static_cast<double>(kMaxTensorElements))
    throw InvalidInputError(file_message(path_, "dataset '" + name + "' claims " +
                                                    std::to_string(elements) +
                                                    " elements (more than the bound of " +
                                                    std::to_string(kMaxTensorElements) + ")"));
  return {dims.begin(), dims.end()};
}

Tensor H5File::read_rows(const std::string& name, int64_t first, int64_t count) const {
  const CrashGuard guard(path_);
  const std::vector<int64_t> full = shape(name);
  if (full.empty() || first < 0 || count < 1 || first + count > full[0])
    throw InvalidInputError(file_message(path_, "rows " + std::to_string(first) + " + " +
                                                    std::to_string(count) + " are outside '" +
                                                    name + "'"));
  Handle ds(H5Dopen2(id_, name.c_str(), H5P_DEFAULT), H5Dclose);
  check_stored(path_, name, ds.get(), full);
  Handle space(H5Dget_space(ds.get()), H5Sclose);
  std::vector<hsize_t> start(full.size(), 0), dims(full.begin(), full.end());
  start[0] = static_cast<hsize_t>(first);
  dims[0] = static_cast<hsize_t>(count);
  Tensor t;
  t.shape.assign(dims.begin(), dims.end());
  t.data.resize(static_cast<size_t>(t.size()));
  Handle mem(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
  if (H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start.data(), nullptr, dims.data(),
                          nullptr) < 0 ||
      H5Dread(ds.get(), H5T_NATIVE_FLOAT, mem.get(), space.get(), H5P_DEFAULT, t.data.data()) < 0)
    throw InvalidInputError(file_message(path_, "cannot read dataset '" + name + "' (truncated?)"));
  const size_t i = first_nonfinite(t.data);
  if (i < t.data.size())
    throw InvalidInputError(file_message(
        path_, "dataset '" + name + "' has a non-finite value in row " +
                   std::to_string(first + static_cast<int64_t>(i) / (t.size() / count))));
  return t;
}

void H5File::write_strings(const std::string& name, const std::vector<std::string>& values) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  const hsize_t n = values.size();
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  Handle dcpl(no_time_tracking(H5Pcreate(H5P_DATASET_CREATE)), H5Pclose);
  Handle ds(
      H5Dcreate2(id_, name.c_str(), type.get(), space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
      H5Dclose);
  std::vector<const char*> ptrs;
  for (const auto& s : values) ptrs.push_back(s.c_str());
  if (!ds.ok() || H5Dwrite(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()) < 0)
    throw IOError(file_message(path_, "cannot write dataset '" + name + "'"));
}

std::vector<std::string> H5File::read_strings(const std::string& name) const {
  const CrashGuard guard(path_);
  if (!has(name)) throw InvalidInputError(file_message(path_, "no dataset '" + name + "'"));
  Handle ds(H5Dopen2(id_, name.c_str(), H5P_DEFAULT), H5Dclose);
  Handle space(H5Dget_space(ds.get()), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n < 0 || n > kMaxStrings)
    throw InvalidInputError(file_message(path_, "dataset '" + name + "' is not a string list"));
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  // Each string through an allocator that refuses more than kMaxStringBytes: a corrupt length
  // made libhdf5 allocate and clear gigabytes for one name.
  Handle xfer(H5Pcreate(H5P_DATASET_XFER), H5Pclose);
  H5Pset_vlen_mem_manager(
      xfer.get(),
      [](size_t size, void*) -> void* {
        return size > kMaxStringBytes ? nullptr : std::malloc(size);
      },
      nullptr, [](void* p, void*) { std::free(p); }, nullptr);
  std::vector<char*> ptrs(static_cast<size_t>(n), nullptr);
  const bool read = H5Dread(ds.get(), type.get(), H5S_ALL, H5S_ALL, xfer.get(), ptrs.data()) >= 0;
  std::vector<std::string> out;
  if (read)
    for (char* p : ptrs) out.emplace_back(p ? p : "");
  H5Dvlen_reclaim(type.get(), space.get(), xfer.get(), ptrs.data());
  if (!read)
    throw InvalidInputError(file_message(path_, "dataset '" + name + "' is not a string list"));
  return out;
}

namespace {
void write_attr(const std::string& path, hid_t file, const std::string& object,
                const std::string& key, hid_t type, const void* value) {
  Handle obj(H5Oopen(file, object.c_str(), H5P_DEFAULT), H5Oclose);
  if (!obj.ok()) throw IOError(file_message(path, "no object '" + object + "' for attribute"));
  if (H5Aexists(obj.get(), key.c_str()) > 0) H5Adelete(obj.get(), key.c_str());
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(obj.get(), key.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose);
  if (!attr.ok() || H5Awrite(attr.get(), type, value) < 0)
    throw IOError(file_message(path, "cannot write attribute '" + key + "'"));
}
}  // namespace

void H5File::set_attribute(const std::string& object, const std::string& key,
                           const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), value.size() + 1);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  write_attr(path_, id_, object, key, type.get(), value.c_str());
}

void H5File::set_attribute(const std::string& object, const std::string& key, double value) {
  write_attr(path_, id_, object, key, H5T_NATIVE_DOUBLE, &value);
}

void H5File::set_attribute(const std::string& object, const std::string& key, int64_t value) {
  write_attr(path_, id_, object, key, H5T_NATIVE_INT64, &value);
}

bool H5File::has_attribute(const std::string& object, const std::string& key) const {
  const CrashGuard guard(path_);
  return H5Aexists_by_name(id_, object.c_str(), key.c_str(), H5P_DEFAULT) > 0;
}

namespace {
// An attribute read into one value must hold one: H5Aread writes all of an array attribute.
bool one_value(hid_t attr) {
  Handle space(H5Aget_space(attr), H5Sclose);
  return space.ok() && H5Sget_simple_extent_npoints(space.get()) == 1;
}
}  // namespace

std::string H5File::string_attribute(const std::string& object, const std::string& key) const {
  const CrashGuard guard(path_);
  if (!has_attribute(object, key))
    throw InvalidInputError(file_message(path_, "missing attribute '" + key + "' on " + object));
  Handle attr(H5Aopen_by_name(id_, object.c_str(), key.c_str(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose);
  Handle type(H5Aget_type(attr.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) > 0 ||
      !one_value(attr.get()) || H5Tget_size(type.get()) > kMaxAttributeBytes)
    throw InvalidInputError(file_message(path_, "attribute '" + key + "' is not a fixed string"));
  std::string value(H5Tget_size(type.get()), '\0');
  if (H5Aread(attr.get(), type.get(), value.data()) < 0)
    throw InvalidInputError(file_message(path_, "cannot read attribute '" + key + "'"));
  value.resize(value.find('\0') == std::string::npos ? value.size() : value.find('\0'));
  return value;
}

double H5File::number_attribute(const std::string& object, const std::string& key) const {
  const CrashGuard guard(path_);
  if (!has_attribute(object, key))
    throw InvalidInputError(file_message(path_, "missing attribute '" + key + "' on " + object));
  Handle attr(H5Aopen_by_name(id_, object.c_str(), key.c_str(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose);
  Handle type(H5Aget_type(attr.get()), H5Tclose);
  const auto cls = H5Tget_class(type.get());
  if ((cls != H5T_FLOAT && cls != H5T_INTEGER) || !one_value(attr.get()))
    throw InvalidInputError(file_message(path_, "attribute '" + key + "' is not a number"));
  double v = 0;
  if (H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &v) < 0)
    throw InvalidInputError(file_message(path_, "cannot read attribute '" + key + "'"));
  return v;
}

int64_t H5File::integer_attribute(const std::string& object, const std::string& key, int64_t lo,
                                  int64_t hi) const {
  const double v = number_attribute(object, key);
  if (!(v >= static_cast<double>(lo) && v <= static_cast<double>(hi)) || v != std::floor(v))
    throw InvalidInputError(file_message(path_, "attribute '" + key + "' is not an integer in [" +
                                                    std::to_string(lo) + ", " + std::to_string(hi) +
                                                    "]"));
  return static_cast<int64_t>(v);
}

}  // namespace bonnet
