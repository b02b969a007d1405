#pragma once
// Every block of a world file and the keys it accepts: the one list the loader checks
// keys against, and that tests compare with docs/worlds.md both ways, so that the page
// cannot name a key the loader refuses or leave out a key it takes.

#include <string_view>
#include <vector>

namespace formation::detail {

struct SchemaBlock {
  const char* name;               ///< as docs/worlds.md heads its table: "time", "robots[]", ...
  std::vector<const char*> keys;  ///< in the order the page lists them
};

/// Every block, in the page's order.
const std::vector<SchemaBlock>& world_schema();

/// The keys of one block; a name not in the schema is a programming error (std::logic_error).
const std::vector<const char*>& schema_keys(std::string_view block);

}  // namespace formation::detail
