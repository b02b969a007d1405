#pragma once
/// @file version.hpp

#include <string>

namespace formation {

/// This library's version, "MAJOR.MINOR.PATCH".
const char* version();
/// One line naming the versions of the libraries it runs on (Box2D, yaml-cpp, Eigen).
std::string dependency_versions();

}  // namespace formation
