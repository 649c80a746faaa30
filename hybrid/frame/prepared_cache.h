// The import of an object kept in the cache folder (hybrid/io/cache_folder.h), so that the
// render tasks of a shot never import again what thicket prepare imported once: the classified
// mesh, the aggregate in its priority order with its measured statistics (group colours, r, k1,
// coverage factors, occluder shares) and its patches, everything prepare_object makes.
//
// A file is named by the fingerprint of everything its import read: the object's resolved
// description (generator parameters, absolute paths, placement, order seed, colour, smoothing),
// the classification and measurement settings, the size and time of every file in a mesh's
// folder (its .mtl and textures), and the build of thicket that made it (another build may
// import differently). The key itself is stored in the file and compared on reading, so a
// collision of fingerprints is a miss, never another object. Files are written atomically
// (files/atomic_file.h): two processes preparing one object at once write the same bytes under
// the same name, and a reader sees a whole file or none. A file that is not whole (checksum) is
// a miss too.
//
// An aggregate's elements are kept in an element file beside the object's (stochastic/
// element_file.h, named by prepared_elements_file): a render task maps it and reads only the
// prefix its frame keeps, as it reads a packed asset, instead of copying the whole aggregate
// into memory. The object file names it and checks that it is the one written with it (the
// key's fingerprint, its size); one that is not is a miss, like a file not whole.
#pragma once

#include <optional>
#include <string>

#include "hybrid/frame/prepared_object.h"

namespace thicket::hybrid {

// The cache key of `d` prepared with these settings, or "" when the object is not cached: an
// element file (already prepared by thicket pack: only its header is read at import), or a mesh
// whose folder is too large to stamp.
std::string prepared_cache_key(const ObjectDescription& d, const SimplificationSettings& settings,
                               const PrepareOptions& options);

// The file that holds the object of `key` in `folder`.
std::string prepared_cache_file(const std::string& folder, const std::string& key);

// The object stored under `key`, or nothing when the file (or its element file) is missing, of
// another key or not whole. An aggregate comes back as its mapped element file
// (PreparedObject::element_file), in world space (position 0, scale 1), with its statistics as
// stored: simplified, it gives the same elements, bit for bit, as the imported object. What the description sets outside import (id, name, simplify, the object's own
// simplification, motion) is the caller's to set.
std::optional<PreparedObject> load_prepared_object(const std::string& file, const std::string& key);

// The element file beside the object file `file`: the same name, .thkelem.
std::string prepared_elements_file(const std::string& file);

// Stores `o` under `key` (atomically; its aggregate first, into prepared_elements_file(file)). Throws std::runtime_error when the file cannot be written.
void save_prepared_object(const std::string& file, const std::string& key, const PreparedObject& o);

}  // namespace thicket::hybrid
