// Load an experiment file (figures and all), set parameters by path, run, and read a logged
// signal as an Eigen vector. Usage: consumer DIAGRAM.xml
#include <iostream>

#include "blocksim/blocksim.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: consumer diagrams/cobot/exp_5_3_line_free_resize.xml\n";
    return 2;
  }
  try {
    auto m = blocksim::Model::load(argv[1]);
    m.set("dl", 0.04);         // a top-level <param>: resize amplitude [m]
    m.set("rs.s0_1", 0.15);    // a parameter of subsystem instance `rs`
    const blocksim::Result r = m.run();
    const Eigen::VectorXd t = r.t();
    const Eigen::VectorXd l1 = r.column("l1");
    std::cout << "completed " << r.completed() << ", " << t.size() << " rows, l1 in ["
              << l1.minCoeff() << ", " << l1.maxCoeff() << "] m at t_end = " << t[t.size() - 1]
              << " s\n";
    return r.completed() ? 0 : 3;
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
}
