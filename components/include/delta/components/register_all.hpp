#pragma once
#include "delta/runtime/registry.hpp"

namespace delta::components {
// Registers every component type of the project (explicit, no static-initialisation magic).
void RegisterAll(runtime::ComponentRegistry& registry);
}  // namespace delta::components
