#pragma once
// HDF5 tensors: named float32 datasets with shape checks and attributes. Object time tracking
// is off, so equal content gives byte-identical files (the pipeline hashes them).
#include <cstdint>
#include <string>
#include <vector>

namespace bonnet {

/// A dense row-major float32 tensor.
struct Tensor {
  std::vector<int64_t> shape;
  std::vector<float> data;

  int64_t size() const;
  /// "[320, 2, 32, 32]"
  std::string shape_string() const;
};

/// Bounds that refuse a corrupt or hostile file before its claim is allocated
/// (docs/fuzzing.md). A dataset holds at most kMaxTensorElements values (8 GiB of float32) and
/// stores what it claims: at most 1032 (deflate's largest ratio) times its stored bytes, plus
/// 1 MiB, so that chunks never written cannot claim gigabytes of fill values.
constexpr int64_t kMaxTensorElements = int64_t{1} << 31;
constexpr int64_t kMaxStrings = int64_t{1} << 24;       ///< names in a string list
constexpr size_t kMaxAttributeBytes = size_t{1} << 24;  ///< one string attribute

/// RAII handle on an HDF5 file. Errors are InvalidInputError (missing dataset, wrong shape,
/// not an HDF5 file or truncated) or IOError (cannot create), all naming the file.
class H5File {
 public:
  /// Creates (truncating) a file for writing.
  static H5File create(const std::string& path);
  /// Opens an existing file read-only.
  static H5File open(const std::string& path);

  H5File(H5File&& other) noexcept;
  H5File& operator=(H5File&&) = delete;
  H5File(const H5File&) = delete;
  /// Closes without checking (an error path); call close() to finish a written file.
  ~H5File();
  /// Flushes and closes; IOError when the data cannot reach the disk. HDF5 caches writes, so
  /// a full disk or a file size limit surfaces here rather than in write_tensor().
  void close();

  const std::string& path() const { return path_; }
  bool has(const std::string& name) const;

  /// Writes a float32 dataset; chunked + deflate(4) when larger than 64 KiB and `compress`.
  void write_tensor(const std::string& name, const Tensor& t, bool compress = true);
  /// Reads a dataset as float32. `expected_shape` (if non-empty) must match; -1 matches any
  /// extent. Non-finite values are rejected unless allow_nonfinite.
  Tensor read_tensor(const std::string& name, const std::vector<int64_t>& expected_shape = {},
                     bool allow_nonfinite = false) const;
  /// The shape of a dataset without reading it.
  std::vector<int64_t> shape(const std::string& name) const;
  /// Rows `first` … `first + count − 1` along the first axis of a dataset (a hyperslab: only
  /// those chunks are read), shape [count, ...]. Non-finite values are rejected.
  Tensor read_rows(const std::string& name, int64_t first, int64_t count) const;

  /// Creates a float32 dataset [count, ...row] (one chunk per row, deflate(4)) that
  /// write_row() fills one row at a time, so a stack never has to be held in memory.
  void create_rows(const std::string& name, int64_t count, const std::vector<int64_t>& row);
  /// Writes row `index` (the values of one row, any shape of that size).
  void write_row(const std::string& name, int64_t index, const Tensor& row);

  void write_strings(const std::string& name, const std::vector<std::string>& values);
  std::vector<std::string> read_strings(const std::string& name) const;

  /// Attributes on an object ("/" for the file, or a dataset name).
  void set_attribute(const std::string& object, const std::string& key, const std::string& value);
  void set_attribute(const std::string& object, const std::string& key, double value);
  void set_attribute(const std::string& object, const std::string& key, int64_t value);
  bool has_attribute(const std::string& object, const std::string& key) const;
  std::string string_attribute(const std::string& object, const std::string& key) const;
  double number_attribute(const std::string& object, const std::string& key) const;
  /// A number attribute that must be an integer in [lo, hi] (a corrupt file's 1e300 is refused,
  /// not converted).
  int64_t integer_attribute(const std::string& object, const std::string& key, int64_t lo,
                            int64_t hi) const;

 private:
  H5File(std::string path, int64_t id) : path_(std::move(path)), id_(id) {}
  std::string path_;
  int64_t id_ = -1;
};

}  // namespace bonnet
