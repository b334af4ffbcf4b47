#include "afford/constraints/function.hpp"

#include <cmath>
#include <stdexcept>

namespace afford {
namespace {

Matrix3 so3(const Vector& x, int i) {
  return Quaternion(x[i + 3], x[i], x[i + 1], x[i + 2]).normalized().toRotationMatrix();
}
void setSo3(Vector& x, int i, const Matrix3& R) {
  Quaternion q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  x[i] = q.x();
  x[i + 1] = q.y();
  x[i + 2] = q.z();
  x[i + 3] = q.w();
}
SE3 se3(const Vector& x, int i) {
  return SE3(so3(x, i + 3), Vector3(x[i], x[i + 1], x[i + 2]));
}
void setSe3(Vector& x, int i, const SE3& M) {
  x.segment<3>(i) = M.t;
  setSo3(x, i + 3, M.R);
}
SE3 se2(const Vector& x, int i) {
  Matrix3 R = Matrix3::Identity();
  R(0, 0) = x[i + 2];
  R(0, 1) = -x[i + 3];
  R(1, 0) = x[i + 3];
  R(1, 1) = x[i + 2];
  return SE3(R, Vector3(x[i], x[i + 1], 0.0));
}
constexpr int kSe2Rows[3] = {0, 1, 5};

}  // namespace

OutputSpace OutputSpace::Rn(int n) {
  OutputSpace s;
  s.append(OutputFactor::Rn, n);
  return s;
}

OutputSpace& OutputSpace::append(OutputFactor factor, int n) {
  Segment seg{factor, nq_, 0, nv_, 0};
  switch (factor) {
    case OutputFactor::Rn:
      if (n < 0) throw std::invalid_argument("OutputSpace: negative R^n dimension");
      seg.nq = seg.nv = n;
      break;
    case OutputFactor::SO2:
      seg.nq = 2, seg.nv = 1;
      break;
    case OutputFactor::SO3:
      seg.nq = 4, seg.nv = 3;
      break;
    case OutputFactor::SE2:
      seg.nq = 4, seg.nv = 3;
      break;
    case OutputFactor::SE3:
      seg.nq = 7, seg.nv = 6;
      break;
  }
  nq_ += seg.nq;
  nv_ += seg.nv;
  segments_.push_back(seg);
  return *this;
}

bool OutputSpace::isVectorSpace() const {
  for (const auto& s : segments_)
    if (s.factor != OutputFactor::Rn) return false;
  return true;
}

Vector OutputSpace::neutral() const {
  Vector x = Vector::Zero(nq_);
  for (const auto& s : segments_) {
    if (s.factor == OutputFactor::SO2) x[s.idxQ] = 1.0;
    if (s.factor == OutputFactor::SO3) x[s.idxQ + 3] = 1.0;
    if (s.factor == OutputFactor::SE2) x[s.idxQ + 2] = 1.0;
    if (s.factor == OutputFactor::SE3) x[s.idxQ + 6] = 1.0;
  }
  return x;
}

Vector OutputSpace::difference(const Vector& a, const Vector& b) const {
  Vector v(nv_);
  for (const auto& s : segments_) {
    const int i = s.idxQ, k = s.idxV;
    switch (s.factor) {
      case OutputFactor::Rn:
        v.segment(k, s.nv) = b.segment(i, s.nq) - a.segment(i, s.nq);
        break;
      case OutputFactor::SO2:
        v[k] = std::atan2(a[i] * b[i + 1] - a[i + 1] * b[i], a[i] * b[i] + a[i + 1] * b[i + 1]);
        break;
      case OutputFactor::SO3:
        v.segment<3>(k) = log3(so3(a, i).transpose() * so3(b, i));
        break;
      case OutputFactor::SE2: {
        const Vector6 l = log6(se2(a, i).inverse() * se2(b, i));
        for (int r = 0; r < 3; ++r) v[k + r] = l[kSe2Rows[r]];
        break;
      }
      case OutputFactor::SE3:
        v.segment<6>(k) = log6(se3(a, i).inverse() * se3(b, i));
        break;
    }
  }
  return v;
}

void OutputSpace::dDifference(const Vector& a, const Vector& b, Matrix& D) const {
  D.setZero(nv_, nv_);
  for (const auto& s : segments_) {
    const int i = s.idxQ, k = s.idxV;
    switch (s.factor) {
      case OutputFactor::Rn:
      case OutputFactor::SO2:
        D.block(k, k, s.nv, s.nv).setIdentity();
        break;
      case OutputFactor::SO3:
        D.block<3, 3>(k, k) = Jlog3(log3(so3(a, i).transpose() * so3(b, i)));
        break;
      case OutputFactor::SE2: {
        const Matrix6 J = Jlog6(se2(a, i).inverse() * se2(b, i));
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) D(k + r, k + c) = J(kSe2Rows[r], kSe2Rows[c]);
        break;
      }
      case OutputFactor::SE3:
        D.block<6, 6>(k, k) = Jlog6(se3(a, i).inverse() * se3(b, i));
        break;
    }
  }
}

Vector OutputSpace::integrate(const Vector& a, const Vector& v) const {
  Vector x = a;
  for (const auto& s : segments_) {
    const int i = s.idxQ, k = s.idxV;
    switch (s.factor) {
      case OutputFactor::Rn:
        x.segment(i, s.nq) += v.segment(k, s.nv);
        break;
      case OutputFactor::SO2: {
        const double c = std::cos(v[k]), sn = std::sin(v[k]);
        x[i] = a[i] * c - a[i + 1] * sn;
        x[i + 1] = a[i] * sn + a[i + 1] * c;
        break;
      }
      case OutputFactor::SO3:
        setSo3(x, i, so3(a, i) * exp3(v.segment<3>(k)));
        break;
      case OutputFactor::SE2: {
        Vector6 nu = Vector6::Zero();
        for (int r = 0; r < 3; ++r) nu[kSe2Rows[r]] = v[k + r];
        const SE3 M = se2(a, i) * exp6(nu);
        x[i] = M.t.x();
        x[i + 1] = M.t.y();
        x[i + 2] = M.R(0, 0);
        x[i + 3] = M.R(1, 0);
        break;
      }
      case OutputFactor::SE3:
        setSe3(x, i, se3(a, i) * exp6(v.segment<6>(k)));
        break;
    }
  }
  return x;
}

std::string OutputSpace::rowName(int row) const {
  static const char* se3Names[6] = {"tx", "ty", "tz", "rx", "ry", "rz"};
  static const char* se2Names[3] = {"tx", "ty", "rz"};
  static const char* so3Names[3] = {"rx", "ry", "rz"};
  for (const auto& s : segments_) {
    if (row < s.idxV || row >= s.idxV + s.nv) continue;
    const int r = row - s.idxV;
    switch (s.factor) {
      case OutputFactor::Rn:
        return "x[" + std::to_string(row) + "]";
      case OutputFactor::SO2:
        return "theta";
      case OutputFactor::SO3:
        return so3Names[r];
      case OutputFactor::SE2:
        return se2Names[r];
      case OutputFactor::SE3:
        return se3Names[r];
    }
  }
  return "row " + std::to_string(row);
}

}  // namespace afford
