#include "afford/model/configuration.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace afford {
namespace {

void checkSize(const char* what, Eigen::Index got, int expected) {
  if (got != expected) {
    std::ostringstream os;
    os << what << " has size " << got << ", expected " << expected;
    throw std::invalid_argument(os.str());
  }
}

}  // namespace

SE3 floatingPose(const Vector& q, int i) {
  Quaternion quat(q[i + 6], q[i + 3], q[i + 4], q[i + 5]);
  return SE3(quat, Vector3(q[i], q[i + 1], q[i + 2]));
}

void setFloatingPose(Vector& q, int i, const SE3& M) {
  q.segment<3>(i) = M.t;
  Quaternion quat(M.R);
  quat.normalize();
  // Keep qw >= 0 so that the representation of a rotation is unique.
  if (quat.w() < 0) quat.coeffs() = -quat.coeffs();
  q[i + 3] = quat.x();
  q[i + 4] = quat.y();
  q[i + 5] = quat.z();
  q[i + 6] = quat.w();
}

namespace {

// SE(2) exponential of a body twist (vx, vy, w): translation and angle.
void exp2(double vx, double vy, double w, double& tx, double& ty) {
  if (std::abs(w) < 1e-8) {
    tx = vx - 0.5 * w * vy;
    ty = vy + 0.5 * w * vx;
  } else {
    const double s = std::sin(w), c = std::cos(w);
    tx = (s * vx - (1.0 - c) * vy) / w;
    ty = ((1.0 - c) * vx + s * vy) / w;
  }
}

void log2(double tx, double ty, double theta, double& vx, double& vy) {
  double a;
  if (std::abs(theta) < 1e-6) {
    a = 1.0 - theta * theta / 12.0;
  } else {
    a = theta * std::sin(theta) / (2.0 * (1.0 - std::cos(theta)));
  }
  const double b = 0.5 * theta;
  vx = a * tx + b * ty;
  vy = -b * tx + a * ty;
}

}  // namespace

Vector integrate(const Model& model, const Vector& q, const Vector& v) {
  checkSize("configuration", q.size(), model.nq);
  checkSize("tangent vector", v.size(), model.nv);
  Vector out = q;
  for (const Joint& j : model.joints) {
    if (j.nq == 0) continue;
    const int iq = j.idxQ, iv = j.idxV;
    switch (j.type) {
      case JointType::Revolute:
      case JointType::Prismatic:
        out[iq] = q[iq] + v[iv];
        break;
      case JointType::Continuous: {
        const double c = std::cos(v[iv]), s = std::sin(v[iv]);
        out[iq] = q[iq] * c - q[iq + 1] * s;
        out[iq + 1] = q[iq] * s + q[iq + 1] * c;
        break;
      }
      case JointType::Planar: {
        double tx, ty;
        exp2(v[iv], v[iv + 1], v[iv + 2], tx, ty);
        const double c0 = q[iq + 2], s0 = q[iq + 3];
        out[iq] = q[iq] + c0 * tx - s0 * ty;
        out[iq + 1] = q[iq + 1] + s0 * tx + c0 * ty;
        const double c = std::cos(v[iv + 2]), s = std::sin(v[iv + 2]);
        out[iq + 2] = c0 * c - s0 * s;
        out[iq + 3] = s0 * c + c0 * s;
        break;
      }
      case JointType::Floating:
        setFloatingPose(out, iq, floatingPose(q, iq) * exp6(v.segment<6>(iv)));
        break;
      case JointType::Fixed:
        break;
    }
  }
  return out;
}

Vector difference(const Model& model, const Vector& q0, const Vector& q1) {
  checkSize("configuration q0", q0.size(), model.nq);
  checkSize("configuration q1", q1.size(), model.nq);
  Vector v(model.nv);
  for (const Joint& j : model.joints) {
    if (j.nq == 0) continue;
    const int iq = j.idxQ, iv = j.idxV;
    switch (j.type) {
      case JointType::Revolute:
      case JointType::Prismatic:
        v[iv] = q1[iq] - q0[iq];
        break;
      case JointType::Continuous:
        v[iv] = std::atan2(q0[iq] * q1[iq + 1] - q0[iq + 1] * q1[iq],
                           q0[iq] * q1[iq] + q0[iq + 1] * q1[iq + 1]);
        break;
      case JointType::Planar: {
        const double c0 = q0[iq + 2], s0 = q0[iq + 3];
        const double dx = q1[iq] - q0[iq], dy = q1[iq + 1] - q0[iq + 1];
        const double tx = c0 * dx + s0 * dy, ty = -s0 * dx + c0 * dy;
        const double theta =
            std::atan2(c0 * q1[iq + 3] - s0 * q1[iq + 2], c0 * q1[iq + 2] + s0 * q1[iq + 3]);
        log2(tx, ty, theta, v[iv], v[iv + 1]);
        v[iv + 2] = theta;
        break;
      }
      case JointType::Floating:
        v.segment<6>(iv) = log6(floatingPose(q0, iq).inverse() * floatingPose(q1, iq));
        break;
      case JointType::Fixed:
        break;
    }
  }
  return v;
}

Vector interpolate(const Model& model, const Vector& q0, const Vector& q1, double t) {
  if (t <= 0.0) return q0;
  if (t >= 1.0) return q1;
  return integrate(model, q0, t * difference(model, q0, q1));
}

double distance(const Model& model, const Vector& q0, const Vector& q1, const Vector& weights) {
  const Vector d = difference(model, q0, q1);
  if (weights.size() == 0) return d.norm();
  checkSize("distance weights", weights.size(), model.nv);
  return d.cwiseProduct(weights).norm();
}

void normalize(const Model& model, Vector& q) {
  checkSize("configuration", q.size(), model.nq);
  for (const Joint& j : model.joints) {
    if (j.type == JointType::Continuous) {
      q.segment<2>(j.idxQ).normalize();
    } else if (j.type == JointType::Planar) {
      q.segment<2>(j.idxQ + 2).normalize();
    } else if (j.type == JointType::Floating) {
      q.segment<4>(j.idxQ + 3).normalize();
    }
  }
}

bool isNormalized(const Model& model, const Vector& q, double tolerance) {
  for (const Joint& j : model.joints) {
    double n = 1.0;
    if (j.type == JointType::Continuous) n = q.segment<2>(j.idxQ).norm();
    if (j.type == JointType::Planar) n = q.segment<2>(j.idxQ + 2).norm();
    if (j.type == JointType::Floating) n = q.segment<4>(j.idxQ + 3).norm();
    if (std::abs(n - 1.0) > tolerance) return false;
  }
  return true;
}

namespace {
double uniformIn(std::mt19937_64& rng, double lo, double hi, const Joint& j, const char* what) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) {
    throw std::invalid_argument("cannot sample joint '" + j.name + "': its " + what +
                                " bounds are not finite; give the part root bounds");
  }
  std::uniform_real_distribution<double> u(lo, hi);
  return u(rng);
}
}  // namespace

Vector randomConfiguration(const Model& model, std::mt19937_64& rng) {
  Vector q = model.neutralConfiguration();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Vector& lo = model.lowerPositionLimit;
  const Vector& hi = model.upperPositionLimit;
  for (const Joint& j : model.joints) {
    if (j.nq == 0) continue;
    const int i = j.idxQ;
    switch (j.type) {
      case JointType::Revolute:
      case JointType::Prismatic:
        q[i] = uniformIn(rng, lo[i], hi[i], j, "position");
        break;
      case JointType::Continuous: {
        const double a = 2.0 * M_PI * unit(rng);
        q[i] = std::cos(a);
        q[i + 1] = std::sin(a);
        break;
      }
      case JointType::Planar: {
        q[i] = uniformIn(rng, lo[i], hi[i], j, "translation");
        q[i + 1] = uniformIn(rng, lo[i + 1], hi[i + 1], j, "translation");
        const double a = 2.0 * M_PI * unit(rng);
        q[i + 2] = std::cos(a);
        q[i + 3] = std::sin(a);
        break;
      }
      case JointType::Floating: {
        for (int k = 0; k < 3; ++k)
          q[i + k] = uniformIn(rng, lo[i + k], hi[i + k], j, "translation");
        const double u1 = unit(rng), u2 = unit(rng), u3 = unit(rng);
        const Quaternion quat = uniformQuaternion(u1, u2, u3);
        q[i + 3] = quat.x();
        q[i + 4] = quat.y();
        q[i + 5] = quat.z();
        q[i + 6] = quat.w();
        break;
      }
      case JointType::Fixed:
        break;
    }
  }
  return q;
}

void checkConfiguration(const Model& model, const Vector& q) {
  checkSize("configuration", q.size(), model.nq);
  for (int i = 0; i < model.nq; ++i) {
    if (!std::isfinite(q[i])) {
      std::ostringstream os;
      os << "configuration value q[" << i << "] = " << q[i] << " (" << model.describeQIndex(i)
         << ") is not a finite number";
      throw std::invalid_argument(os.str());
    }
  }
  for (const Joint& j : model.joints) {
    double n = 1.0;
    const char* what = nullptr;
    if (j.type == JointType::Continuous) n = q.segment<2>(j.idxQ).norm(), what = "(cos, sin)";
    if (j.type == JointType::Planar) n = q.segment<2>(j.idxQ + 2).norm(), what = "(cos, sin)";
    if (j.type == JointType::Floating) n = q.segment<4>(j.idxQ + 3).norm(), what = "quaternion";
    if (what && std::abs(n - 1.0) > 1e-6) {
      std::ostringstream os;
      os << "joint '" << j.name << "': " << what << " has norm " << n
         << ", expected 1 (call normalize)";
      throw std::invalid_argument(os.str());
    }
  }
}

bool withinBounds(const Model& model, const Vector& q, double tolerance) {
  for (int i = 0; i < model.nq; ++i) {
    if (q[i] < model.lowerPositionLimit[i] - tolerance) return false;
    if (q[i] > model.upperPositionLimit[i] + tolerance) return false;
  }
  return true;
}

void clampToBounds(const Model& model, Vector& q) {
  for (const Joint& j : model.joints) {
    int n = 0;
    if (j.type == JointType::Revolute || j.type == JointType::Prismatic) n = 1;
    if (j.type == JointType::Planar) n = 2;
    if (j.type == JointType::Floating) n = 3;
    for (int k = 0; k < n; ++k) {
      const int i = j.idxQ + k;
      q[i] = std::clamp(q[i], model.lowerPositionLimit[i], model.upperPositionLimit[i]);
    }
  }
}

double jointValue(const Model& model, JointIndex joint, const Vector& q) {
  const Joint& j = model.joints.at(joint);
  if (j.mimicMaster >= 0) {
    return j.mimicMultiplier * jointValue(model, j.mimicMaster, q) + j.mimicOffset;
  }
  switch (j.type) {
    case JointType::Revolute:
    case JointType::Prismatic:
      return q[j.idxQ];
    case JointType::Continuous:
      return std::atan2(q[j.idxQ + 1], q[j.idxQ]);
    default:
      throw std::invalid_argument("joint '" + j.name + "' is not a one-DoF joint");
  }
}

void setJointConfiguration(const Model& model, JointIndex joint, const std::vector<double>& values,
                           Vector& q) {
  const Joint& j = model.joints.at(joint);
  auto expect = [&](std::size_t n, const char* layout) {
    if (values.size() != n)
      throw std::invalid_argument("joint '" + j.name + "' takes " + std::to_string(n) +
                                  " value(s) (" + layout + "), got " +
                                  std::to_string(values.size()));
  };
  for (double v : values)
    if (!std::isfinite(v))
      throw std::invalid_argument("joint '" + j.name + "': value " + std::to_string(v) +
                                  " is not a finite number");
  if (j.mimicMaster >= 0)
    throw std::invalid_argument("joint '" + j.name + "' mimics '" +
                                model.joints[j.mimicMaster].name + "'; set that joint instead");
  const int i = j.idxQ;
  switch (j.type) {
    case JointType::Revolute:
    case JointType::Prismatic:
      expect(1, "position");
      q[i] = values[0];
      break;
    case JointType::Continuous:
      expect(1, "angle");
      q[i] = std::cos(values[0]);
      q[i + 1] = std::sin(values[0]);
      break;
    case JointType::Planar:
      expect(3, "x y theta");
      q[i] = values[0];
      q[i + 1] = values[1];
      q[i + 2] = std::cos(values[2]);
      q[i + 3] = std::sin(values[2]);
      break;
    case JointType::Floating: {
      expect(7, "x y z qx qy qz qw");
      Eigen::Vector4d quat(values[3], values[4], values[5], values[6]);
      if (quat.norm() < 1e-9)
        throw std::invalid_argument("joint '" + j.name + "': the quaternion is zero");
      quat.normalize();
      for (int k = 0; k < 3; ++k) q[i + k] = values[k];
      for (int k = 0; k < 4; ++k) q[i + 3 + k] = quat[k];
      break;
    }
    case JointType::Fixed:
      throw std::invalid_argument("joint '" + j.name + "' is fixed and takes no value");
  }
}

}  // namespace afford
