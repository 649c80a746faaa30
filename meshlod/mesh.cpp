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
  if (!mesh.vertex_colors.empty() && mesh.vertex_colors.size() != mesh.positions.size())
    fail("vertex_colors.size() = " + std::to_string(mesh.vertex_colors.size()) +
         ", expected 0 or 3 per vertex = " + std::to_string(mesh.positions.size()));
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
