find_package(Catch2 2 REQUIRED)

# Fast unit tests (label "fast") run by default and under the sanitizer build; tests on the
# full real-mesh set carry the label "real"; long ones "slow" (not run by CI by default).
add_executable(bonnet_tests
  main.cpp
  mesh/test_io.cpp
  mesh/test_io_formats.cpp
  mesh/test_topology.cpp
  geometry/test_curvature.cpp
  geometry/test_laplacian.cpp
  geometry/test_quaternion.cpp
  geometry/test_triangle_tree.cpp
  io/test_sha256.cpp
  io/test_hdf5.cpp
  io/test_staged_outputs.cpp
  cli/test_stage_app.cpp
  remesh/test_remesh.cpp
  param/test_conformal_map.cpp
  raster/test_representation.cpp
  recon/test_dirac.cpp
  recon/test_reconstruction.cpp
  recon/test_placement.cpp
  linalg/test_cholesky.cpp
  linalg/test_quaternion_matrix.cpp
  render/test_render.cpp
  eval/test_cluster.cpp
  eval/test_generation.cpp
  eval/test_metrics.cpp
  eval/test_predictors.cpp
  eval/test_validity.cpp
)
target_link_libraries(bonnet_tests PRIVATE bonnet_common bonnet_validity Catch2::Catch2 ZLIB::ZLIB)
target_precompile_headers(bonnet_tests PRIVATE ${BONNET_PRECOMPILED_HEADERS} <catch2/catch.hpp>)
# main.cpp defines CATCH_CONFIG_MAIN before including Catch, so it cannot take the header.
set_source_files_properties(main.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
# The paper's teeth (not in the repository); tests that need them skip without them.
set(BONNET_TEETH_DIR "${CMAKE_SOURCE_DIR}/../shared/data/teeth" CACHE PATH "the teeth dataset")
target_compile_definitions(bonnet_tests PRIVATE BONNET_MESH_DIR="${BONNET_MESH_DIR}"
                                                BONNET_TEETH_DIR="${BONNET_TEETH_DIR}")

# The fuzz harnesses' regression corpora, replayed through the real readers.
add_subdirectory(fuzz)

# Catch2 tags map to ctest labels: [real] -> real, [slow] -> slow, the rest -> fast.
# COST is what ctest -j starts first on a fresh build, which has no timing history: the
# longest tests (roughly their seconds on 2 cores), so that none is left to run alone at the end.
# The fast unit tests in two processes of about equal length (the reconstruction cases, the
# rest), so that ctest -j runs them side by side; under the sanitizers they are the longest.
add_test(NAME unit COMMAND bonnet_tests "~[real]~[slow]~[recon]")
add_test(NAME unit_recon COMMAND bonnet_tests "[recon]~[real]~[slow]")
set_tests_properties(unit PROPERTIES LABELS fast COST 50)
set_tests_properties(unit_recon PROPERTIES LABELS fast COST 60)
# The real-mesh tests in two processes, so that ctest -j runs the reconstruction half (the
# longest) beside the rest.
add_test(NAME real_meshes COMMAND bonnet_tests "[real]~[recon]~[slow]")
add_test(NAME real_reconstruction COMMAND bonnet_tests "[real][recon]~[slow]")
set_tests_properties(real_meshes PROPERTIES LABELS real COST 250)
set_tests_properties(real_reconstruction PROPERTIES LABELS real COST 400)
add_test(NAME slow COMMAND bonnet_tests "[slow]")
set_tests_properties(slow PROPERTIES LABELS slow)

# Stage binaries end to end: exit codes, messages, manifests, atomic outputs.
add_test(NAME stage_remesh COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stages/test_remesh_cli.sh
         $<TARGET_FILE:bonnet-remesh> ${BONNET_MESH_DIR})
set_tests_properties(stage_remesh PROPERTIES LABELS fast)
add_test(NAME stage_param COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stages/test_param_cli.sh
         ${CMAKE_BINARY_DIR}/bin ${BONNET_MESH_DIR})
set_tests_properties(stage_param PROPERTIES LABELS fast)
add_test(NAME pipeline_dag COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/test_make_dag.sh
         ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/bin ${BONNET_MESH_DIR})
set_tests_properties(pipeline_dag PROPERTIES LABELS "fast;reruns" COST 120)
add_test(NAME stage_raster COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stages/test_raster_cli.sh
         ${CMAKE_BINARY_DIR}/bin ${BONNET_MESH_DIR})
set_tests_properties(stage_raster PROPERTIES LABELS fast)
add_test(NAME stage_recon COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stages/test_recon_cli.sh
         ${CMAKE_BINARY_DIR}/bin ${BONNET_MESH_DIR})
set_tests_properties(stage_recon PROPERTIES LABELS fast)
# Folded limb-free surfaces at 10k: direct and round-trip reconstruction targets (label real).
add_test(NAME folded_surfaces COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stages/test_folded.sh
         ${CMAKE_BINARY_DIR}/bin 3)
set_tests_properties(folded_surfaces PROPERTIES LABELS real COST 600)
# Cortex-hard folds at 10k (issue 36's targets), remeshed with --pin-min-slot 1 (label real).
add_test(NAME cortex_folds COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stages/test_folded.sh
         ${CMAKE_BINARY_DIR}/bin 2 cortex)
set_tests_properties(cortex_folds PROPERTIES LABELS real COST 300)
# The CGAL disks at 5k: mushroom's round trip at the issue's 1 %, lion-head's and
# mannequin-devil's at their measured level (label real).
add_test(NAME disk_round_trips COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stages/test_disks.sh
         ${CMAKE_BINARY_DIR}/bin ${BONNET_MESH_DIR})
set_tests_properties(disk_round_trips PROPERTIES LABELS real COST 100)
# Ten of the paper's teeth at 5k: direct targets, round trip at its measured level (label real;
# skipped without the data).
add_test(NAME teeth COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stages/test_teeth.sh
         ${CMAKE_BINARY_DIR}/bin ${BONNET_TEETH_DIR} 10)
set_tests_properties(teeth PROPERTIES LABELS real SKIP_RETURN_CODE 77 COST 500)
# --help, pipelines/params and manifests agree for every stage (learning stages when built).
add_test(NAME stage_options COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stages/test_params.sh
         ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/bin ${BONNET_MESH_DIR})
set_tests_properties(stage_options PROPERTIES LABELS fast COST 35)
# Every stage on a full disk: exit 1, one line, the older output intact.
add_test(NAME stage_faults COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stages/test_faults.sh
         ${CMAKE_BINARY_DIR}/bin ${BONNET_MESH_DIR})
set_tests_properties(stage_faults PROPERTIES LABELS "fast;reruns" COST 30)
# Every stage byte-identical at --threads 1 and 2 (the learning stages: see the script).
add_test(NAME stage_determinism COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stages/test_determinism.sh
         ${CMAKE_BINARY_DIR}/bin ${BONNET_MESH_DIR})
set_tests_properties(stage_determinism PROPERTIES LABELS "fast;reruns" COST 30)
if(BONNET_WITH_LEARN)
  set(_learn ON)
else()
  set(_learn OFF)
endif()
set_tests_properties(stage_options stage_faults stage_determinism PROPERTIES ENVIRONMENT
                     BONNET_WITH_LEARN=${_learn})
if(BONNET_WITH_LEARN)
  add_test(NAME stage_learn COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stages/test_learn_cli.sh
           ${CMAKE_BINARY_DIR}/bin ${BONNET_MESH_DIR})
  set_tests_properties(stage_learn PROPERTIES LABELS fast COST 70)
  # Held-out class separation of the generative model on a small generated family.
  add_test(NAME learn_heldout COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stages/test_learn_heldout.sh
           ${CMAKE_BINARY_DIR}/bin)
  set_tests_properties(learn_heldout PROPERTIES LABELS fast COST 60)
  add_test(NAME pipeline_applications COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/test_applications.sh
           ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/bin ${BONNET_MESH_DIR})
  set_tests_properties(pipeline_applications PROPERTIES LABELS fast COST 250)
endif()
# A real one-node Slurm on localhost (needs slurm-wlm and munge); label slurm.
add_test(NAME pipeline_slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/test_slurm.sh
         ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/bin ${BONNET_MESH_DIR})
# Its cost is set high so that it starts first: it mostly waits on the scheduler
# (scripts/run-tests.sh gives it a slot beyond the cores).
set_tests_properties(pipeline_slurm PROPERTIES LABELS slurm COST 2000)
