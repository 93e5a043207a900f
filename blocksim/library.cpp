// libblocksim.so (blocksim/CMakeLists.txt): the engine, the solvers, every built-in block and the
// library entry point (blocksim/blocksim.h) in one shared library, so that the blocksim command,
// the Python module, a program of its own and the block plugins they load
// (engine/loading/plugins.h) share one copy of the engine: one registry, one set of vtables and
// type_info, exceptions that cross from a plugin to its host. Its code is the whole of the
// static archives it is linked from; this file only gives the target a source.
