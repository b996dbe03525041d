#pragma once
// The representation tensor (docs/design.md#representation, #grids): mean curvature half-density h
// and log vertex density log 𝔡 of a shape, resampled on the fixed icosphere grid.
//
// Sphere: float32 [F0·4^L, 2, P, P] (default L = 2, P = 32: [320, 2, 32, 32]); channel 0 = h,
// channel 1 = log 𝔡 (domain_log_density below), whose integral over the domain is the vertex
// count. Values reach the grid by a least-squares fit or by inverse-distance weighting
// (RasterOptions::h_fit, density_fit), and come back by locating the icosphere face,
// projecting to its patch and interpolating bilinearly.
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "io/hdf5.h"
#include "mesh/mesh.h"

namespace bonnet {

/// What the tensor's channels hold.
enum class RasterChannels {
  kCurvature,  ///< h, log 𝔡 (the representation)
  kCoords      ///< x, y, z of the surface (the paper's coordinate baseline; not invariant)
};

NLOHMANN_JSON_SERIALIZE_ENUM(RasterChannels, {{RasterChannels::kCurvature, "curvature"},
                                              {RasterChannels::kCoords, "coords"}})

/// How h reaches the grid.
enum class RasterFit {
  kAuto,  ///< fit on the sphere, idw on the disk (docs/design.md#representation)
  kIdw,   ///< inverse-distance weighting of the k nearest faces at every grid point
  kFit    ///< least squares through the bilinear lookup, pulled toward the IDW values
};

NLOHMANN_JSON_SERIALIZE_ENUM(RasterFit, {{RasterFit::kAuto, "auto"},
                                         {RasterFit::kIdw, "idw"},
                                         {RasterFit::kFit, "fit"}})

/// log 𝔡 per vertex of the parameterization uv: 𝔡_v = (a_v / ā) / A_v with a_v and A_v the
/// barycentric vertex areas on the surface and on the domain (docs/design.md#representation).
/// For an equal-area remesh this is 1/A_v; where the remesh is not equal-area (a folded
/// surface's is not) it still carries the surface's area element, which cvt
/// turns into the target areas the calibration imposes, and on a disk's rim it does not
/// double as 1/A_v does (a boundary vertex's A_v is half a cell, and so is its a_v).
Eigen::VectorXd domain_log_density(const Mesh& surface, const Eigen::MatrixXd& uv);

/// The channel names written to the `channels` attribute.
std::vector<std::string> channel_names(RasterChannels channels);

struct RasterOptions {
  RasterChannels channels = RasterChannels::kCurvature;
  int level = 2;
  int disk_size = 256;
  int patch = 32;
  int knn = 8;
  // 6 stays close to the nearest sample, which keeps the face-to-face variation of h; 2
  // halves W.
  double idw_power = 6.0;
  // How h reaches the grid: idw (each grid value from the nearest faces) or fit (the grid
  // values whose bilinear lookup at the face barycentres is closest to h in Σ_f (h − h_f)²,
  // the W-norm). auto = fit on the sphere, where no measured round trip got worse, idw on
  // the disk, where some did (docs/design.md#representation, the figures in docs/results.md).
  RasterFit h_fit = RasterFit::kAuto;
  // The same for log 𝔡 (per vertex, at the vertices; fitted values are kept within the range
  // of the vertices IDW weighs). auto = fit on a limb-free sphere (kLimbFreeBelow), where it
  // lowered the folded round trips' Hausdorff; idw on limbed spheres and on disks, where it
  // went both ways (docs/design.md#representation, "The density fit" in docs/results.md).
  RasterFit density_fit = RasterFit::kAuto;
  double fit_regularization = 0.3;
};

/// The flags of RasterOptions with their help: the one place they are described.
template <class F>
void for_each_option(RasterOptions& o, F&& f) {
  f("level", o.level, "sphere: icosphere subdivision level L");
  f("patch", o.patch, "sphere: patch resolution P");
  f("disk-size", o.disk_size, "disk: grid size n of the [C, n, n] tensor");
  f("knn", o.knn, "nearest samples per inverse-distance-weighted grid value");
  f("idw-power", o.idw_power, "inverse-distance weight = 1 / distance^power");
  f("h-fit", o.h_fit,
    "auto (fit on the sphere, idw on the disk) | idw (h from the nearest faces at each grid "
    "point) | fit (least squares through the bilinear lookup at the face barycentres)");
  f("density-fit", o.density_fit,
    "the same choice for log density (per vertex, at the vertices); auto = fit on a limb-free "
    "sphere (under 0.75 % of the faces compressed 100-fold), idw otherwise");
  f("fit-regularization", o.fit_regularization,
    "fit: weight pulling each grid value toward its IDW value (per grid point, against 1 per "
    "face)");
  f("channels", o.channels,
    "curvature (h, log density) | coords (x, y, z: the coordinate baseline)");
}

struct Representation {
  std::string domain = "sphere";
  int level = 2;                                             ///< sphere
  int patch = 32;                                            ///< sphere: P; disk: grid size n
  double half_width = 0;                                     ///< patch half-width l
  int64_t vertex_count = 0;                                  ///< of the remeshed surface
  double surface_area = 0;                                   ///< of the remeshed surface
  std::vector<std::string> channels = {"h", "log_density"};  ///< or x, y, z
  Tensor tensor;                     ///< sphere [F, C, P, P]; disk [C, n, n] (C = channels.size())
  double compressed_face_share = 0;  ///< of the map (compressed_face_share), when rasterized
  bool density_fitted = false;       ///< log 𝔡 fitted (density_fit), when rasterized
  nlohmann::json provenance = nlohmann::json::object();  ///< tool version, params, inputs
};

/// Rasterizes a surface (remeshed mesh) given its aligned spherical parameterization `S`
/// (#V x 3, same vertex order). Throws InvalidInputError for mismatched sizes / points off
/// the sphere.
Representation rasterize_sphere(const Mesh& surface, const Eigen::MatrixXd& S,
                                const RasterOptions& options);

/// The same from given sample values: h per face (at the normalized face barycentres of S)
/// and log 𝔡 per vertex of S, to re-rasterize looked-up values. Without a surface to tell
/// limbs from folds, density_fit auto takes IDW here.
Tensor rasterize_values(const Mesh& connectivity, const Eigen::MatrixXd& S,
                        const Eigen::VectorXd& face_h, const Eigen::VectorXd& vertex_log_density,
                        const RasterOptions& options);

/// Disk: tensor [2, n, n] on the square grid of DiskGrid (Schwarz–Christoffel image of the
/// disk); `D` (#V x 3, z = 0) is the aligned disk parameterization. 𝔡_v = 1 / vertex area in
/// the disk.
Representation rasterize_disk(const Mesh& surface, const Eigen::MatrixXd& D,
                              const RasterOptions& options);

/// True when the channels are the coordinate baseline's x, y, z.
bool is_coords(const Representation& rep);
/// Whether the tensor lives on the sphere (else on the disk).
bool is_sphere(const Representation& rep);
/// The axis of the channels in one item's shape: 1 of the sphere's [F, C, P, P], 0 of the
/// disk's [C, n, n].
int channel_axis(const Representation& rep);

/// Each channel's minimum and maximum over the tensor, in channel order.
std::vector<std::pair<double, double>> channel_ranges(const Representation& rep);

/// Values at unit vectors `points` (#N x 3): #N x C, one column per channel (h, log 𝔡).
Eigen::MatrixXd lookup_sphere(const Representation& rep, const Eigen::MatrixXd& points);

/// Values at points of the unit disk (#N x 3, z ignored): #N x C.
Eigen::MatrixXd lookup_disk(const Representation& rep, const Eigen::MatrixXd& points);

/// lookup_sphere or lookup_disk by rep.domain.
Eigen::MatrixXd lookup(const Representation& rep, const Eigen::MatrixXd& points);

/// A linear resampling of a grid onto itself, the same for every channel and every shape of
/// a grid: out[s] = Σ_k weight[4s + k] · in[index[4s + k]] over the spatial positions s of one
/// channel (sphere: F·P·P, ordered face, row, column; disk: n·n, row-major).
struct GridResampling {
  int64_t points = 0;
  std::vector<int32_t> index;  ///< 4 per position (bilinear stencil)
  std::vector<float> weight;   ///< 4 per position, summing to 1
};

/// The grid of the shape turned by the rotation R: the value at grid point p is the input's
/// value at Rᵀ·p (bilinear lookup). Rotations are isometries of the sphere, so h and log 𝔡
/// stay what they are, only moved.
GridResampling sphere_rotation_resampling(int level, int patch, const Eigen::Matrix3d& R);

/// The disk grid of size n turned by `angle` (radians, counter-clockwise) about the centre.
GridResampling disk_rotation_resampling(int n, double angle);

/// Whether two representations (or a stack's grid and another) share domain, item shape and
/// channels: what stacking, comparing and judging tensors item by item needs.
bool same_grid(const Representation& a, const Representation& b);
/// "sphere [320, 2, 32, 32] (h,log_density)": the grid in error messages.
std::string grid_description(const Representation& r);

/// Writes `/representation` with the attributes of docs/design.md#representation (domain, level,
/// patch, patch_half_width, channels, vertex_count, surface_area, provenance JSON).
void write_representation(const std::string& path, const Representation& rep);

/// Reads and validates a representation file: shape consistent with its attributes, finite
/// values. Throws InvalidInputError naming the file.
Representation read_representation(const std::string& path);

/// A stacked training set (the output of bonnet-stack).
/// Interpolation in representation space: (1 − t)·a + t·b channel by channel (h; log 𝔡,
/// i.e. a geometric blend of the densities; or x, y, z), surface area and vertex count
/// blended the same way (cvt realizes the blended density's own ∫𝔡 dA). Meaningful for
/// tensors aligned alike (align --mode landmarks). Throws InvalidInputError when the grids or
/// channels differ.
Representation blend_representations(const Representation& a, const Representation& b, double t);

/// The `interpolate` stage: blends at t = i/(steps − 1), i = 0 … steps − 1.
struct InterpolateOptions {
  int steps = 5;
};

/// The flags of InterpolateOptions with their help: the one place they are described.
template <class F>
void for_each_option(InterpolateOptions& o, F&& f) {
  f("steps", o.steps, "blends, both shapes included (>= 2)");
}

struct RepresentationStack {
  Representation grid;  ///< domain, level, patch, channels; grid.tensor holds one item's shape
  Tensor data;          ///< [N, ...] (N = names.size())
  std::vector<std::string> names;
  std::vector<double> surface_area, vertex_count;  ///< per item
  int64_t count() const { return static_cast<int64_t>(names.size()); }
};

/// Reads and validates a stack (or a single representation file as a stack of one). Throws
/// InvalidInputError naming the file: no items, shapes inconsistent with the attributes,
/// non-finite values.
RepresentationStack read_representation_stack(const std::string& path);

/// A stack whose items are read on demand, for training sets larger than memory: `info` is
/// read_representation_stack's result with `data` left empty, and rows() reads items by index
/// (one HDF5 chunk per item). Throws InvalidInputError naming the file, as the full reader
/// does (non-finite values when the row holding them is read).
class StackRows {
 public:
  explicit StackRows(const std::string& path);
  const RepresentationStack& info() const { return info_; }
  /// Items `first` … `first + count − 1`: [count, ...item].
  Tensor rows(int64_t first, int64_t count) const;

 private:
  std::string path_;
  H5File file_;
  RepresentationStack info_;
  Tensor single_;  ///< a single representation file: its one item
};

/// Gathers representations of one domain and shape into `/representation` [N, ...] with a
/// `/names` string dataset. Throws InvalidInputError if they disagree.
/// Inputs of another domain than `domain` ("sphere", "disk"; empty = all must agree) are
/// skipped and listed in `skipped`.
struct StackOptions {
  std::string names;
  std::string domain;
};

/// The flags of StackOptions with their help: the one place they are described.
template <class F>
void for_each_option(StackOptions& o, F&& f) {
  f("names", o.names, "comma-separated names (empty: the file names without extension)");
  f("domain", o.domain,
    "keep only the inputs of this domain: sphere | disk (empty: all, which must agree)");
}

void stack_representations(const std::vector<std::string>& inputs,
                           const std::vector<std::string>& names, const std::string& output,
                           const std::string& domain = "",
                           std::vector<std::string>* skipped = nullptr);

}  // namespace bonnet
