#include "python/interruptible.h"

#include <pybind11/pybind11.h>

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

namespace py = pybind11;

namespace pyinterrupt {

void run(const std::function<void()>& work, std::atomic<bool>& stop, PyObject* pending[3]) {
  std::mutex mu;
  std::condition_variable cv;
  bool finished = false;
  std::exception_ptr error;
  {
    py::gil_scoped_release release;
    std::thread runner([&] {
      try {
        work();
      } catch (...) {
        error = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(mu);
      finished = true;
      cv.notify_all();
    });
    std::unique_lock<std::mutex> lock(mu);
    while (!finished) {
      cv.wait_for(lock, std::chrono::milliseconds(50));
      if (finished || stop.load()) continue;
      lock.unlock();
      {
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) {
          PyErr_Fetch(&pending[0], &pending[1], &pending[2]);
          stop.store(true);
        }
      }
      lock.lock();
    }
    lock.unlock();
    runner.join();
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace pyinterrupt
