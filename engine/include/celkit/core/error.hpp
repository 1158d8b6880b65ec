// Typed errors of the engine. Engine code throws these and never exits; the CLI catches them at the
// top and prints one line.
#pragma once

#include <stdexcept>
#include <string>

namespace celkit {

// Base of every error celkit throws on purpose.
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A file could not be read, parsed or written (message names the file and what was wrong).
class IoError : public Error {
public:
    using Error::Error;
};

// A caller passed a value outside the documented range (message names the parameter).
class InvalidArgument : public Error {
public:
    using Error::Error;
};

}  // namespace celkit
