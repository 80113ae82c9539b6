// vessel_motion: the process. Its role's binding is in binding.cpp.
#include "shipland/components/bindings.hpp"

int main(int argc, char** argv) {
  namespace components = shipland::components;
  components::ReplayOverrides overrides;
  return components::RunComponent(
      argc, argv, shipland::sim::topology::kVesselMotion,
      [&](components::Component& c) { return components::BindVesselMotion(c, overrides); },
      [&](CLI::App& app) { components::AddReplayOptions(app, overrides); });
}
