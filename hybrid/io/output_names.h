// Object and instance names become file names (`thicket simplify SCENE -o DIR` writes one file
// per object); a name comes from a file the user may not have written, so it never becomes a
// path as it is: "../../escaped" must not write outside DIR, "a/b" is not a folder, and two
// objects with one name must not overwrite each other.
#pragma once

#include <set>
#include <string>

namespace thicket::hybrid {

class OutputNames {
 public:
  // A file stem for `name`, unique among those this object gave: every byte that is not a
  // letter, digit, '-', '_', '.' or a space becomes '_' (so '/' and NUL cannot appear), a
  // leading '.' becomes '_' (no "..", no hidden files), empty becomes "object", it is cut to
  // 200 bytes (room for an extension within the 255 a file name may have), and a stem already
  // given gets "-2", "-3", ... (compared case-insensitively, for file systems that fold case).
  std::string stem_for(const std::string& name);

 private:
  std::set<std::string> given_;  // lower-cased
};

}  // namespace thicket::hybrid
