#pragma once
// tadds::Error: the one exception type the library throws for bad input and bad configuration.
// Its message always names the thing at fault (file and line, key, topic, profile or sample).
// Library code never calls exit(); run-time faults of the filter are reported as health states,
// not as exceptions.

#include <stdexcept>
#include <string>

namespace tadds {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An input that cannot be read any further (the OS reported a read error): fatal, never a bad
/// row to skip, since reading again fails again.
class ReadError : public Error {
 public:
  using Error::Error;
};

/// Where the library's warnings go (a torn final CSV line, ...): the handler set here, stderr by
/// default. The CLI sends them to its log.
using WarningHandler = void (*)(const std::string& message);
void set_warning_handler(WarningHandler h);
void warn(const std::string& message);

}  // namespace tadds
