#pragma once
/// @file cancel.hpp
/// Stopping long work on request (Ctrl-C, SIGTERM, a time limit of your own).

#include <functional>
#include <stdexcept>

namespace formation {

/// Work was stopped because a CancelCheck returned true; nothing is written.
class Cancelled : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Asked between pieces of work (reading, generating, checking, stepping); returning
/// true stops the work with Cancelled. Empty: never cancelled. It should be cheap.
using CancelCheck = std::function<bool()>;

}  // namespace formation
