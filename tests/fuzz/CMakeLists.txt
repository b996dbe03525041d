# One harness per file-facing entry point (docs/fuzzing.md). With BONNET_FUZZ each is a
# libFuzzer binary fuzz/fuzz-<name>; otherwise each is a replay binary that the test suite runs
# over corpus/<name> (the inputs that once were findings, and one valid file each).
# bonnet_harness() leaves the target's name in BONNET_HARNESS_TARGET.
set(BONNET_FUZZ_DIR ${CMAKE_BINARY_DIR}/fuzz)

function(bonnet_harness name source)
  if(BONNET_FUZZ)
    set(target fuzz-${name})
    add_executable(${target} ${source})
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    set(target fuzz-replay-${name})
    add_executable(${target} ${source} replay_main.cpp)
    add_test(NAME fuzz_corpus_${name}
             COMMAND ${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz_corpus_${name} PROPERTIES LABELS fast)
  endif()
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${BONNET_FUZZ_DIR})
  target_link_libraries(${target} PRIVATE ${ARGN})
  # bonnet_common's precompiled header does not fit LibTorch's ABI define.
  if(NOT name STREQUAL "model_config")
    target_precompile_headers(${target} REUSE_FROM bonnet_common)
  endif()
  set(BONNET_HARNESS_TARGET ${target} PARENT_SCOPE)
endfunction()

# The mesh readers: the file name's extension picks the reader (none: FreeSurfer).
foreach(pair ply:input.ply off:input.off obj:input.obj stl:input.stl gifti:input.gii
             gifti_gz:input.gii.gz freesurfer:lh.pial)
  string(REPLACE ":" ";" pair ${pair})
  list(GET pair 0 format)
  list(GET pair 1 file)
  bonnet_harness(mesh_${format} fuzz_mesh.cpp bonnet_common)
  target_compile_definitions(${BONNET_HARNESS_TARGET} PRIVATE BONNET_FUZZ_FILE_NAME="${file}")
endforeach()
bonnet_harness(hdf5 fuzz_hdf5.cpp bonnet_common)
bonnet_harness(json fuzz_json.cpp bonnet_common)
if(BONNET_WITH_LEARN)
  bonnet_harness(model_config fuzz_model_config.cpp bonnet_learn ${TORCH_LIBRARIES})
endif()
