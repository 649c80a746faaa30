// Interleaving a Mesh's vertex attributes (see attribute_transfer.h).
#include "meshlod/attribute_transfer.h"

#include <algorithm>

namespace thicket::meshlod::detail {

std::vector<float> AttributeLayout::interleave(const Mesh& m) const {
  const size_t n = m.vertex_count(), a = size_t(stride);
  std::vector<float> out(a * n);
  auto put = [&](const std::vector<float>& values, int offset, size_t width) {
    if (offset < 0) return;
    for (size_t v = 0; v < n; ++v)
      std::copy(&values[width * v], &values[width * v] + width, &out[a * v + size_t(offset)]);
  };
  put(m.vertex_colors, color, 3);
  put(m.vertex_normals, normal, 3);
  put(m.texcoords, texcoord, 2);
  return out;
}

void AttributeLayout::append_to(Mesh& m, const float* a) const {
  if (color >= 0) m.vertex_colors.insert(m.vertex_colors.end(), a + color, a + color + 3);
  if (normal >= 0) m.vertex_normals.insert(m.vertex_normals.end(), a + normal, a + normal + 3);
  if (texcoord >= 0) m.texcoords.insert(m.texcoords.end(), a + texcoord, a + texcoord + 2);
}

}  // namespace thicket::meshlod::detail
