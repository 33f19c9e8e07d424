// A shared library that is not a blocksim plugin.
extern "C" int some_function() { return 42; }
