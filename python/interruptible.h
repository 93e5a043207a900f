#pragma once
// Long work from Python that Ctrl-C can stop: a run, a sweep, an animation.
#include <Python.h>

#include <atomic>
#include <functional>

namespace pyinterrupt {

// Runs `work` with the GIL released on a thread of its own while this (the calling) thread
// polls Python's signal handlers every 50 ms: Ctrl-C sets `stop` (the work stops early) and
// leaves the KeyboardInterrupt fetched in `pending` (three nulls when none). Any exception of
// the work is rethrown here once the GIL is back. Call with the GIL held.
void run(const std::function<void()>& work, std::atomic<bool>& stop, PyObject* pending[3]);

}  // namespace pyinterrupt
