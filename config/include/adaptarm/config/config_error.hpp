#pragma once
#include <stdexcept>
#include <string>

namespace adaptarm::config {

/// A configuration file is unusable. what() reads "FILE:LINE: key 'a.b': <problem>, got '<value>'"
/// so the user can go straight to the offending entry.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace adaptarm::config
