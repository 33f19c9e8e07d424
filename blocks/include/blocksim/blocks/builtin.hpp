// Registers every built-in block type: one explicit line per type in builtin.cpp.
#pragma once

namespace blocksim {
class Registry;
void register_builtin_blocks(Registry& registry);
}  // namespace blocksim
