#include "tests/support/tolerances.h"

#include <cmath>
#include <sstream>

namespace tests {

NearResult near(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, Tol tol) {
  NearResult r;
  std::ostringstream os;
  os.precision(17);
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    r.ok = false;
    os << "shape mismatch: " << a.rows() << "x" << a.cols() << " vs " << b.rows() << "x"
       << b.cols();
    r.message = os.str();
    return r;
  }
  double worst = -1.0;
  Eigen::Index wi = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    const double d = std::abs(a.data()[i] - b.data()[i]);
    const double allowed = tol.abs + tol.rel * std::abs(b.data()[i]);
    const double excess = std::isfinite(d) ? d - allowed : INFINITY;
    if (!(d <= allowed)) r.ok = false;
    if (excess > worst || worst < 0) {
      worst = excess;
      wi = i;
    }
  }
  if (a.size() > 0) {
    const double d = std::abs(a.data()[wi] - b.data()[wi]);
    os << "worst index " << wi << ": got " << a.data()[wi] << ", expected " << b.data()[wi]
       << ", |diff| = " << d << ", allowed " << tol.abs << " + " << tol.rel << "*|expected|";
    if (a.size() > 1 && a.size() <= 12) {
      os << "\n  got      [" << Eigen::Map<const Eigen::RowVectorXd>(a.data(), a.size()) << "]";
      os << "\n  expected [" << Eigen::Map<const Eigen::RowVectorXd>(b.data(), b.size()) << "]";
    }
  }
  r.message = os.str();
  return r;
}

NearResult near(double a, double b, Tol tol) {
  return near(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, b), tol);
}

}  // namespace tests
