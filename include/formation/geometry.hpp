#pragma once
/// @file geometry.hpp
/// Deprecated: the clearances are in clearance.hpp. This forwarding header stays for one
/// release, so that programs built against the installed package keep building.
#include <formation/clearance.hpp>
