#pragma once
// Generated shapes judged against a reference set (Achlioptas et al. 2018, Yang et al. 2019):
// coverage, minimum matching distance and 1-nearest-neighbour accuracy on a matrix of
// distances, and the Chamfer distances between meshes that those figures are defined on.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "mesh/mesh.h"

namespace bonnet {

/// Samples against a labelled reference set.
struct GenerationScores {
  int64_t count = 0;                        ///< samples
  std::map<std::string, double> class_mix;  ///< share of samples per k-NN class of the reference
  double coverage = 0;  ///< COV: share of reference shapes that are some sample's nearest
  double mmd = 0;       ///< MMD: mean over the reference of the distance to the nearest sample
  double one_nna = 0;   ///< leave-one-out 1-NN accuracy of sample against reference (0.5 ideal)
  double sample_to_reference = 0;     ///< median distance of a sample to its nearest reference
  double reference_to_reference = 0;  ///< median of the same among the reference shapes
  std::vector<Eigen::Index> nearest;  ///< per sample, its nearest reference
  std::vector<double> nearest_distance;
  std::vector<std::string> nearest_name;  ///< the nearest references' names, where known
};

/// The scores from distances: SR [samples x reference], RR [reference x reference], SS
/// [samples x samples] (symmetric; diagonals ignored). labels: the reference's classes, as
/// indices into `classes`; k: neighbours of the class vote.
GenerationScores judge_generation(const Eigen::MatrixXd& SR, const Eigen::MatrixXd& RR,
                                  const Eigen::MatrixXd& SS, const std::vector<int>& labels,
                                  const std::vector<std::string>& classes, int k);

/// Per sample, its nearest reference and the distance, from SR [samples x reference] alone
/// (the other fields but count and sample_to_reference left empty).
GenerationScores nearest_references(const Eigen::MatrixXd& SR);

nlohmann::json to_json(const GenerationScores& g, const std::string& space);

struct SetChamferOptions {
  int points = 2048;       ///< surface points per shape
  int rotations = 72;      ///< uniform rotations searched besides the 24 of the PCA frames
  int icp_iterations = 8;  ///< point-to-point ICP of the two best starts
  int k = 5;               ///< neighbours of the class vote
  std::string classes;     ///< class map JSON {"name": "class"}; empty: name less its digits
  int threads = 1;         ///< not a flag: the stage's --threads
};

/// The flags of SetChamferOptions with their help: the one place they are described.
template <class F>
void for_each_option(SetChamferOptions& o, F&& f) {
  f("set-points", o.points, "--generated: surface points per shape");
  f("set-rotations", o.rotations,
    "--generated: uniform rotations tried besides the 24 of the PCA frames");
  f("set-icp-iterations", o.icp_iterations, "--generated: ICP iterations of the two best starts");
  f("k", o.k, "--generated: neighbours of the class vote");
  f("classes", o.classes,
    "--generated: class map JSON {\"name\": \"class\"} of the references (empty: file name "
    "less its digits)");
}

/// Progress callback: (pairs done, pairs in all).
using PairProgress = std::function<void(int64_t, int64_t)>;

/// Symmetric matrix of CD-L1 between every pair of `meshes`, each centred (area-weighted) and
/// scaled to unit RMS radius (the surface's, docs/design.md#metrics), the second rigidly
/// aligned onto the first: the starts (PCA frames, uniform rotations) ranked on 128 points,
/// the two best refined by ICP on 512; CD-L1 = ½(mean NN a→b + b→a) over `points` points, in
/// units of the RMS radius. No reflections. Deterministic for any thread count.
Eigen::MatrixXd pairwise_chamfer(const std::vector<Mesh>& meshes, const SetChamferOptions& options,
                                 const PairProgress& progress = {});

/// The same distance between every mesh of `a` and every mesh of `b`: [a x b].
Eigen::MatrixXd cross_chamfer(const std::vector<Mesh>& a, const std::vector<Mesh>& b,
                              const SetChamferOptions& options, const PairProgress& progress = {});

/// Generated meshes against reference meshes (named by `reference_names`, their classes by
/// options.classes) in CD-L1 (pairwise_chamfer over both sets together); with `nearest_only`
/// only each sample's nearest reference (cross_chamfer: for a large reference set such as a
/// training set, where the pairs among the references would cost the most). Throws
/// InvalidInputError for fewer than 2 samples or references, or (unless nearest_only) fewer
/// than 2 classes.
GenerationScores judge_generated_meshes(const std::vector<Mesh>& samples,
                                        const std::vector<Mesh>& references,
                                        const std::vector<std::string>& reference_names,
                                        const SetChamferOptions& options, bool nearest_only = false,
                                        const PairProgress& progress = {});

}  // namespace bonnet
