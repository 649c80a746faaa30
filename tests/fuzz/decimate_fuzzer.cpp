// Fuzzes decimation of arbitrary polygons: bytes become a mesh (vertices on a small integer
// grid, so coincident points, slivers, fans, non-manifold edges and self-intersections are
// common; faces are fans of polygons of 3 to 16 corners), decimated to a quarter of its faces.
// meshlod must either refuse it with std::invalid_argument or return a valid mesh no larger than
// its input; nothing else may escape, crash, hang or trip a sanitizer.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "meshlod/mesh.h"
#include "meshlod/simplify.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 4) return 0;
  using namespace thicket::meshlod;
  Mesh mesh;
  const size_t vertices = 3 + data[0] % 61;  // up to 63 points
  size_t at = 1;
  for (size_t v = 0; v < vertices; ++v) {
    for (int k = 0; k < 3; ++k) {
      const uint8_t b = at < size ? data[at++] : static_cast<uint8_t>(v * 7 + k);
      mesh.positions.push_back(static_cast<float>(b % 16) * 0.25f);
    }
  }
  while (at + 1 < size && mesh.indices.size() < 3 * 2000) {
    const size_t corners = 3 + data[at++] % 14;
    uint32_t first = 0, previous = 0;
    for (size_t c = 0; c < corners && at < size; ++c) {
      const uint32_t v = data[at++] % vertices;
      if (c == 0) first = v;
      if (c >= 2) mesh.indices.insert(mesh.indices.end(), {first, previous, v});
      previous = v;
    }
  }
  if (mesh.indices.empty()) return 0;
  SimplifyRequest request;
  request.target_faces = std::max<size_t>(1, mesh.face_count() / 4);
  SimplifyResult result;
  try {
    result = simplify(mesh, request);
  } catch (const std::invalid_argument&) {
    return 0;  // refused as unrepairable input: allowed
  }
  validate_mesh(result.mesh, "decimated");  // a malformed output escapes as an exception: a crash
  if (result.mesh.face_count() > mesh.face_count()) std::abort();
  return 0;
}
