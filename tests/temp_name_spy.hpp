#pragma once
// A record of the templates the code under test hands to mkstemp and mkstemps
// (temp_name_spy.cpp interposes both, then calls the C library's). A writer that
// builds its temporary name itself, and so could be sent through a link planted at
// that name, leaves no record: the symlink tests read this to fail on such a writer.
#include <string>
#include <vector>

namespace formation::test {

/// Starts a fresh record.
void clear_temp_templates();
/// The templates passed since the last clear, as given (still ending in XXXXXX).
std::vector<std::string> temp_templates();

}  // namespace formation::test
