// error.hpp — the one exception type for bad input and failed I/O. Its message is the single line the
// program prints before exiting with a non-zero status: it names the file and the field or line.
#pragma once

#include <stdexcept>
#include <string>

namespace scarp {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace scarp
