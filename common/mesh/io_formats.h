#pragma once
// Readers of the formats beside OFF/OBJ/PLY/STL (internal to mesh/io.cpp's dispatch).
#include <string>

#include "mesh/io.h"

namespace bonnet {

/// GIFTI surface (.gii, or .gii.gz gzipped): the first NIFTI_INTENT_POINTSET and
/// NIFTI_INTENT_TRIANGLE arrays, encodings ASCII, Base64Binary and GZipBase64Binary, either
/// endianness and indexing order. `data` is the file's bytes.
PolygonSoup read_gifti(const std::string& path, const std::string& data);

/// True when `data` starts with a FreeSurfer surface magic number (triangle or quad).
bool is_freesurfer_surface(const std::string& data);

/// FreeSurfer binary triangle surface (lh.pial, rh.white, ...).
PolygonSoup read_freesurfer(const std::string& path, const std::string& data);

}  // namespace bonnet
