#pragma once
// Triangle-mesh files: OFF, PLY (ASCII and binary little-endian) and OBJ in, the same out, and
// VTK XML PolyData (.vtp) with named per-vertex and per-face arrays for ParaView.
// Readers report errors as "file:line: what" (InputError) and validate the result
// (closed, oriented, manifold, finite, non-degenerate, outward).
#include <string>
#include <vector>

#include "mesh/shapes.h"

namespace rbc::mesh {

/// Reads by extension (.off, .ply, .obj; case-insensitive).
Surface read_mesh(const std::string& path);
/// Writes by extension (.off, .ply, .obj), atomically.
void write_mesh(const std::string& path, const TriMesh& mesh, const std::vector<double>& x);

/// A named data array on a .vtp: `components` values per vertex (or per face).
struct DataArray {
  std::string name;
  int components = 1;
  std::vector<double> values;
};
void write_vtp(const std::string& path, const TriMesh& mesh, const std::vector<double>& x,
               const std::vector<DataArray>& point_data, const std::vector<DataArray>& cell_data);

}  // namespace rbc::mesh
