// Outputs are written to a temporary file beside the target and renamed into place, so a failed
// or interrupted run never leaves a partial file and never destroys an earlier good one.
#pragma once

#include <string>

namespace thicket::hybrid {

// Throws std::runtime_error naming the path if the file cannot be written.
void write_file_atomically(const std::string& path, const std::string& content);

}  // namespace thicket::hybrid
