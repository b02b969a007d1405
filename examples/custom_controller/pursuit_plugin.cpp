// The plug-in's entry point: `formation --plugin libpursuit.so` calls it once.
#include "pursuit.hpp"

#include <formation/plugin.hpp>

FORMATION_PLUGIN { pursuit::register_pursuit(); }
