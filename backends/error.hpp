// error.hpp — the one exception type of scarp, for bad input, failed I/O and a backend that cannot run. Its
// message is the single line the program prints before exiting with a non-zero status: it names the file and the
// field or line. It lives in the lowest C++ layer (backends/) so that every layer above throws the same type.
#pragma once

#include <stdexcept>
#include <string>

namespace scarp {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace scarp
