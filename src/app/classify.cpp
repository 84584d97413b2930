// `rbcshape classify MESH`: the shape class of a final mesh, with the numbers behind the call.
#include <cstdio>

#include "analysis/shape_class.h"
#include "app/commands.h"
#include "io/run_folder.h"
#include "mesh/mesh_io.h"

namespace rbc::app {

int classify(const std::string& mesh_file, bool json) {
  const mesh::Surface s = mesh::read_mesh(mesh_file);
  const analysis::ShapeClass c = analysis::classify_shape(s.mesh, s.x);
  if (json) {
    std::printf("%s\n", io::shape_json(c).dump(2).c_str());
    return kOk;
  }
  std::printf("%s: %s\n", mesh_file.c_str(), analysis::describe(c).c_str());
  std::printf("  spicules %d, concave regions %d%s, cup depth %.3f, cup opening %.3f, crenation %.3f\n", c.spicules,
              c.concave_regions, c.opposite_dimples ? " (two, facing opposite ways)" : "", c.cup_depth, c.cup_opening,
              c.crenation);
  if (c.spicules_measured > 0)
    std::printf("  spicule height %.3f µm, base width %.3f µm (medians of %d)\n", c.spicule_height,
                c.spicule_base_width, c.spicules_measured);
  std::printf("  asphericity %.4f, reduced volume %.4f, h = H·R from %.2f to %.2f, roughness %.2f\n", c.asphericity,
              c.reduced_volume, c.h_min, c.h_max, c.roughness);
  return kOk;
}

}  // namespace rbc::app
