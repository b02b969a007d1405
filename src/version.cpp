#include <formation/version.hpp>

#include <Eigen/Core>

namespace formation {

const char* version() { return FORMATION_VERSION; }

std::string dependency_versions() {
  // Box2D 2.4.1 still reports 2.4.0 in b2_version, so the version CMake found is used.
  return std::string("Box2D ") + FORMATION_BOX2D_VERSION + ", Eigen " + std::to_string(EIGEN_WORLD_VERSION) + "." +
         std::to_string(EIGEN_MAJOR_VERSION) + "." + std::to_string(EIGEN_MINOR_VERSION) + ", yaml-cpp " +
         FORMATION_YAML_CPP_VERSION;
}

}  // namespace formation
