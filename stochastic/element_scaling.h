// How a kept element is enlarged by its area scale s (section 3.3): "scaling can be in one
// dimension (e.g. the width of curves) or in two dimensions". A thin leaf or a blade of grass
// widened by s keeps its length, so it stays the shape it was and still reaches where it did;
// scaling it by sqrt(s) both ways would lengthen it into its neighbours. A roundish leaf has no
// preferred direction, so it grows both ways.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace thicket::stochastic {

struct Aggregate;

enum class ElementScaling : uint8_t {
  area = 0,   // both in-plane directions by sqrt(s)
  width = 1,  // only across the element's length, by s
};

// The element's length axis: the segment between a and b where a is the vertex farthest from
// vertex 0 and b the vertex farthest from a (the exact diameter for convex outlines whose
// tips are vertices: diamonds, blades, strips). Returns the length |b - a|; axis receives the
// unit direction (zero for a degenerate element).
double element_length_axis(const float* positions, size_t vertex_count, double axis[3]);

// Width scaling for elements at least `min_elongation` times longer than wide, where the width
// is area / length (exact for a rectangle, half the widest width of a diamond). 4 separates the
// sagebrush leaves (20 x 8 mm diamonds: elongation 5) from squares (1) and discs (about 1.3).
ElementScaling choose_scaling(const float* positions, size_t vertex_count, double area,
                              double min_elongation = 4.0);

// choose_scaling for every element of an aggregate, from its triangles' areas; width for every
// curve element (curves are scaled in one dimension, their radius: curves.h scale_curve).
std::vector<ElementScaling> choose_scaling(const Aggregate& aggregate,
                                           double min_elongation = 4.0);

// Writes the element's vertex_count vertices (3 floats each) into out, scaled about their
// centroid so that a planar element's area is multiplied by s exactly: by sqrt(s) in every
// direction (area), or by s across the length axis only (width) until the element is as wide
// as it is long (its widest extent across the axis equals its length), and past that by the
// remaining factor sqrt both ways, so no element ever becomes wider than it is long. out may
// not alias in.
void scale_element(const float* in, size_t vertex_count, double s, ElementScaling kind,
                   float* out);

}  // namespace thicket::stochastic
