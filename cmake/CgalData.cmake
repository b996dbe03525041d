# Real meshes for tests and the bundled example set come from Debian's libcgal-demo
# (data.tar.gz). They are extracted once into the build tree.
set(BONNET_CGAL_DATA_TARBALL "/usr/share/doc/libcgal-dev/data.tar.gz" CACHE FILEPATH
    "CGAL demo data archive (Debian package libcgal-demo)")
set(BONNET_MESH_DIR "${CMAKE_BINARY_DIR}/data/meshes")
if(NOT EXISTS "${BONNET_MESH_DIR}/cow.off")
  if(EXISTS "${BONNET_CGAL_DATA_TARBALL}")
    message(STATUS "Extracting CGAL meshes from ${BONNET_CGAL_DATA_TARBALL}")
    file(MAKE_DIRECTORY "${CMAKE_BINARY_DIR}/data")
    execute_process(
      COMMAND ${CMAKE_COMMAND} -E tar xzf "${BONNET_CGAL_DATA_TARBALL}" data/meshes
      WORKING_DIRECTORY "${CMAKE_BINARY_DIR}" RESULT_VARIABLE _bonnet_tar_rc)
    if(NOT _bonnet_tar_rc EQUAL 0)
      message(WARNING "Could not extract ${BONNET_CGAL_DATA_TARBALL}; real-mesh tests will fail")
    endif()
  else()
    message(WARNING "${BONNET_CGAL_DATA_TARBALL} not found (install libcgal-demo); real-mesh tests will fail")
  endif()
endif()
