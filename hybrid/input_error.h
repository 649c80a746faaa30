// Errors in what the user gave thicket (files, keys, values): the CLI reports them with exit
// code 2. The message always names the file and, where there is one, the line or key.
#pragma once

#include <stdexcept>
#include <string>

namespace thicket::hybrid {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace thicket::hybrid
