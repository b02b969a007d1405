#include "model.hpp"

namespace formation::detail {

const Model& model_of(ModelType t) {
  switch (t) {
    case ModelType::Unicycle: return models::unicycle();
    case ModelType::DifferentialDrive: return models::differential_drive();
    default: return models::double_integrator();
  }
}

}  // namespace formation::detail
