#pragma once
/// @file network.hpp
/// Deprecated: the communication graph's measures are in graph.hpp (the message passing
/// of a run is not public). This forwarding header stays for one release, so that
/// programs built against the installed package keep building.
#include <formation/graph.hpp>
