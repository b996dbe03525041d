#pragma once
// The triangle mesh type every stage uses: OpenMesh's half-edge structure with double
// precision points (parameterizations must sit on the unit sphere to 1e-9, which float32
// cannot hold).
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <Eigen/Dense>

namespace bonnet {

struct MeshTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
  VertexAttributes(OpenMesh::Attributes::Status);
  EdgeAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status);
  HalfedgeAttributes(OpenMesh::Attributes::PrevHalfedge);
};

using Mesh = OpenMesh::TriMesh_ArrayKernelT<MeshTraits>;
using VertexHandle = Mesh::VertexHandle;
using FaceHandle = Mesh::FaceHandle;
using EdgeHandle = Mesh::EdgeHandle;
using HalfedgeHandle = Mesh::HalfedgeHandle;

inline Eigen::Vector3d to_eigen(const OpenMesh::Vec3d& p) {
  return {p[0], p[1], p[2]};
}
inline OpenMesh::Vec3d to_openmesh(const Eigen::Vector3d& p) {
  return {p[0], p[1], p[2]};
}

/// Vertex positions, #V x 3.
Eigen::MatrixXd vertex_matrix(const Mesh& mesh);
/// Moves the vertices to the rows of X (#V x 3); the connectivity stays.
void set_vertex_matrix(Mesh& mesh, const Eigen::MatrixXd& X);
/// Triangle vertex indices, #F x 3, counter-clockwise seen from outside.
Eigen::MatrixXi face_matrix(const Mesh& mesh);
/// Builds a mesh from #V x 3 positions and #F x 3 indices, without checks (see topology.h
/// for the validating constructor).
Mesh mesh_from_matrices(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

/// Diagonal of the axis-aligned bounding box.
double bounding_box_diagonal(const Mesh& mesh);

}  // namespace bonnet
