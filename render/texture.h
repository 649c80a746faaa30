// A surface's textures: an albedo image and an alpha mask, looked up through OpenImageIO's
// TextureSystem (mipmapped and filtered) with the mesh's per-vertex texture coordinates.
#pragma once

#include <stdexcept>
#include <string>

namespace thicket::render {

// Texture coordinates (TriangleMesh::texcoords, QuadMesh::texcoords) are (u, v) per vertex with
// OBJ's convention: (0, 0) is the image's bottom-left corner, v up; both wrap periodically.
// Image files are any format OpenImageIO reads; untiled or unmipped files are mipmapped on the
// fly (the TextureSystem's automip). 8-bit and 16-bit images are decoded from sRGB to linear
// after filtering unless their colour space is a linear one (an untagged image, "sRGB" and a
// PNG's gAMA chunk, "Gamma2.2", are all decoded); float images are taken as linear. An albedo is a
// reflectance: a filtered colour outside [0, 1] is clamped to it, and non-finite texels (NaN,
// infinities in a float image) read as 0, in the albedo and in the mask alike.
struct SurfaceTexture {
  // The albedo image: its RGB (a one-channel image's grey) multiplies the mesh's colours (face,
  // vertex or mesh colour, as OBJ's map_Kd multiplies Kd). An RGBA image is filtered with its
  // colour premultiplied by its alpha (as OpenImageIO reads PNG and EXR stores it) and divided
  // by the filtered alpha: the alpha-weighted mean colour of the footprint, so that far cards
  // never take the colour of their transparent texels. Empty: untextured.
  std::string albedo;
  // The alpha mask: its alpha channel (the one ImageSpec::alpha_channel names, else the last of
  // two or four channels, else the first). Where the bilinear alpha of the finest level is below
  // alpha_cutoff the surface is a hole for every ray (camera, shadow and sky alike). Empty: opaque,
  // and no Embree filter function is installed, so opaque geometry costs nothing extra.
  std::string alpha;
  float alpha_cutoff = 0.5f;  // in (0, 1]; glTF's alphaCutoff default
  bool empty() const { return albedo.empty() && alpha.empty(); }
};

// What render() throws when a texture cannot be read: when it is bound (a file that does not open)
// and after a frame in which a lookup failed (a file whose header reads but whose pixels do not,
// a truncated PNG). The message names the texture file and OpenImageIO's reason.
class TextureError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace thicket::render
