// Hair models in Cem Yuksel's HAIR format (cyHair, cemyuksel.com/research/hairmodels), the
// format most published hair models come in: polylines with a thickness and a colour per point.
//
//   header, 128 bytes, little-endian:
//     char     signature[4]    "HAIR"
//     uint32   hair_count
//     uint32   point_count
//     uint32   arrays          bit 0 segments, 1 points, 2 thickness, 3 transparency, 4 colours
//     uint32   default_segments     per hair when there is no segments array
//     float    default_thickness    when there is no thickness array
//     float    default_transparency
//     float    default_color[3]
//     char     info[88]
//   then the arrays that `arrays` names, in this order: uint16 segments[hair_count],
//   float points[3 * point_count], float thickness[point_count], float
//   transparency[point_count], float colors[3 * point_count].
//
// Hair h has segments[h] segments over segments[h] + 1 consecutive points. Thickness is the
// hair's width at a point (a curve radius of thickness / 2); colours are taken as linear RGB
// albedo; transparency is not used by thicket (its renderer draws hair opaque).
#pragma once

#include <cstdint>
#include <string>

#include "hybrid/io/simplified_part.h"
#include "stochastic/aggregate.h"

namespace thicket::hybrid {

// True when the file starts with the HAIR signature (whatever its extension).
bool is_hair_file(const std::string& path);

// The hairs of a HAIR file as an aggregate of linear curve elements, one element per hair
// (hairs of no segment are left out), each hair's colour the mean of its points', all in group
// 0. Every count and size is checked against the file's length before anything is allocated
// from it. Throws InputError naming the file and what is wrong (the header field, or the hair
// or point).
stochastic::Aggregate load_hair(const std::string& path);

// Writes the curves of `part` (kept hairs: any basis; cubic segments are written as 8 chords
// each) as a HAIR file with segments, points, thickness and colour arrays, atomically. Throws
// std::runtime_error naming the path if it cannot be written, InputError if a chain has more
// segments than the format's 65,535 per hair.
void write_hair(const std::string& path, const SimplifiedPart& part);

}  // namespace thicket::hybrid
