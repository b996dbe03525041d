configure_file(core/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/core/version.h @ONLY)

# The Bonnet library every stage links. No LibTorch here: it lives in learn/ only.
add_library(bonnet_common STATIC
  mesh/mesh.cpp
  mesh/io.cpp
  mesh/io_neuro.cpp
  mesh/topology.cpp
  mesh/primitives.cpp
  geometry/curvature.cpp
  geometry/quality.cpp
  geometry/triangle_tree.cpp
  io/sha256.cpp
  io/hdf5.cpp
  io/manifest.cpp
  io/staged_outputs.cpp
  cli/progress.cpp
  cli/stage_app.cpp
  remesh/remesh.cpp
  geometry/laplacian.cpp
  linalg/blas_threads.cpp
  linalg/cholesky.cpp
  linalg/eigen.cpp
  linalg/quaternion_matrix.cpp
  param/conformal_map.cpp
  param/mobius.cpp
  param/parameterize.cpp
  param/transfer.cpp
  raster/icosphere_grid.cpp
  raster/disk_grid.cpp
  recon/dirac.cpp
  recon/placement.cpp
  recon/spin.cpp
  recon/targets.cpp
  recon/cvt.cpp
  recon/area_calibration.cpp
  eval/metrics.cpp
  eval/rigid.cpp
  eval/generation.cpp
  eval/cluster.cpp
  eval/latent.cpp
  eval/predictors.cpp
  render/font.cpp
  render/render.cpp
  render/sheet.cpp
  render/plot.cpp
  render/latent_plot.cpp
  render/tensor_image.cpp
  raster/representation.cpp
  raster/density.cpp
)
target_include_directories(bonnet_common PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_BINARY_DIR}/generated
  ${HDF5_INCLUDE_DIRS}
  ${CHOLMOD_INCLUDE_DIR}
  ${ARPACK_INCLUDE_DIR})
target_compile_definitions(bonnet_common PUBLIC _USE_MATH_DEFINES)
target_precompile_headers(bonnet_common PRIVATE ${BONNET_PRECOMPILED_HEADERS})
target_link_libraries(bonnet_common PUBLIC
  OpenMeshCore
  Eigen3::Eigen
  nlohmann_json::nlohmann_json
  CLI11::CLI11
  nanoflann::nanoflann
  ${HDF5_C_LIBRARIES}
  ${CHOLMOD_LIBRARY}
  ${ARPACK_LIBRARY}
  qhull_r
  PNG::PNG
  ZLIB::ZLIB
  ${CMAKE_DL_LIBS})

# The validity check's self-intersection test (CGAL, ~20 s to compile): its own library, so
# only the stages that check validity compile and link it.
add_library(bonnet_validity STATIC eval/validity.cpp)
target_link_libraries(bonnet_validity PUBLIC bonnet_common PRIVATE CGAL::CGAL)

# The learning code: the only place that includes <torch/torch.h> (each such file costs ~20 s
# to compile). Its public header learn/vae.h is LibTorch-free.
if(BONNET_WITH_LEARN)
add_library(bonnet_learn STATIC
  learn/network.cpp
  learn/train.cpp
  learn/sample.cpp
  learn/samples_io.cpp
)
target_link_libraries(bonnet_learn PUBLIC bonnet_common PRIVATE ${TORCH_LIBRARIES})
endif()
