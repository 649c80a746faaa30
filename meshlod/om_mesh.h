// internal: OpenMesh's triangle mesh in double precision, as the collapse engine and repair_mesh
// hold a Mesh. Not part of the public API.
#pragma once

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

namespace thicket::meshlod::detail {

// Double precision: quadrics are sums of squares, and float loses them on large meshes.
struct Traits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using OmMesh = OpenMesh::TriMesh_ArrayKernelT<Traits>;
using Vec3 = OpenMesh::Vec3d;
using VH = OmMesh::VertexHandle;
using FH = OmMesh::FaceHandle;
using HH = OmMesh::HalfedgeHandle;
using EH = OmMesh::EdgeHandle;

}  // namespace thicket::meshlod::detail
