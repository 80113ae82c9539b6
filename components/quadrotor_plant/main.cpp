// quadrotor_plant: the process. Its role's binding is in binding.cpp.
#include "shipland/components/bindings.hpp"

int main(int argc, char** argv) {
  namespace components = shipland::components;
  return components::RunComponent(argc, argv, shipland::sim::topology::kQuadrotorPlant,
                                  components::BindQuadrotorPlant);
}
