#include "meshlod/mesh.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace thicket::meshlod {

void validate_mesh(const Mesh& mesh, const char* what) {
  const std::string name = what ? what : "mesh";
  auto fail = [&](const std::string& problem) {
    throw std::invalid_argument("thicket::meshlod: " + name + ": " + problem);
  };
  if (mesh.positions.size() % 3 != 0)
    fail("positions.size() = " + std::to_string(mesh.positions.size()) + " is not a multiple of 3");
  if (mesh.indices.size() % 3 != 0)
    fail("indices.size() = " + std::to_string(mesh.indices.size()) + " is not a multiple of 3");
  const size_t n = mesh.vertex_count();
  // OpenMesh handles are signed 32-bit ints.
  if (n > static_cast<size_t>(std::numeric_limits<int>::max()))
    fail(std::to_string(n) + " vertices is more than a 32-bit signed index can address");
  auto check_attribute = [&](const std::vector<float>& values, size_t per_vertex,
                             const char* field) {
    if (!values.empty() && values.size() != per_vertex * n)
      fail(std::string(field) + ".size() = " + std::to_string(values.size()) + ", expected 0 or " +
           std::to_string(per_vertex) + " per vertex = " + std::to_string(per_vertex * n));
    for (size_t i = 0; i < values.size(); ++i)
      if (!std::isfinite(values[i]))
        fail("vertex " + std::to_string(i / per_vertex) + " has a non-finite value in " + field);
  };
  check_attribute(mesh.vertex_colors, 3, "vertex_colors");
  check_attribute(mesh.vertex_normals, 3, "vertex_normals");
  check_attribute(mesh.texcoords, 2, "texcoords");
  for (size_t i = 0; i < mesh.positions.size(); ++i)
    if (!std::isfinite(mesh.positions[i]))
      fail("vertex " + std::to_string(i / 3) + " has a non-finite coordinate");
  for (size_t i = 0; i < mesh.indices.size(); ++i)
    if (mesh.indices[i] >= n)
      fail("triangle " + std::to_string(i / 3) + " references vertex " +
           std::to_string(mesh.indices[i]) + ", but the mesh has only " + std::to_string(n) +
           " vertices");
}

}  // namespace thicket::meshlod
