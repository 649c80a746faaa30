// Internal to stochastic (simplify.cpp): the enlargement of many kept triangle elements at once,
// bit-identical to scale_element on each. Quads scaled by area (the common leaf) take a vector
// path on processors with AVX (one quad at a time) or AVX-512 (two at a time, and a block of
// nothing else with no per-element test); every other element goes through scale_element.
#pragma once

#include <cstddef>

#include "stochastic/aggregate.h"

namespace thicket::stochastic {

// Writes the vertices of the consecutive triangle elements [first, first + count) of `a`,
// element first + i enlarged by s[i] > 0 with its own scaling kind, as scale_element(...,
// s[i], kind, ...) would write them, one after another into `out` (the block's vertices in
// order: a.vertex_offsets[first + count] - a.vertex_offsets[first] of them). None of the
// elements may be a curve. out may not alias the view.
void scale_triangle_elements(const AggregateView& a, size_t first, size_t count, const double* s,
                             float* out);

// The paths, so that tests can hold each one the processor runs to scale_element's bits:
// portable (scale_element per element), avx and avx512. scale_triangle_elements above takes
// the fastest the processor supports.
enum class ScalePath { portable, avx, avx512 };
bool scale_path_supported(ScalePath path);
void scale_triangle_elements(const AggregateView& a, size_t first, size_t count, const double* s,
                             float* out, ScalePath path);

}  // namespace thicket::stochastic
