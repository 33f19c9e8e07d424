// Registers every built-in block type: one explicit line per type in builtin.cpp.
#pragma once

namespace blocksim {
class Registry;
void register_builtin_blocks(Registry& registry);
// Simulink's names of the built-in types ("TransferFcn", "Saturate", ...) as aliases
// (simulink_aliases.cpp); called by register_builtin_blocks.
void register_simulink_aliases(Registry& registry);
}  // namespace blocksim
