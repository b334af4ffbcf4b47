#include "afford/constraints/continuity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "afford/model/configuration.hpp"

namespace afford {

const char* toString(ProjectionStatus s) {
  switch (s) {
    case ProjectionStatus::Complete:
      return "complete";
    case ProjectionStatus::NotContinuous:
      return "not-continuous";
    case ProjectionStatus::Singular:
      return "singular";
    case ProjectionStatus::ProjectionFailed:
      return "projection-failed";
    case ProjectionStatus::InvalidStart:
      return "invalid-start";
    case ProjectionStatus::MaxSamples:
      return "max-samples";
  }
  return "?";
}

namespace {

Vector scatterFree(const Solver& solver, const Vector& u) {
  Vector v = Vector::Zero(solver.model().nv);
  for (int k = 0; k < solver.reducedSize(); ++k) v[solver.freeVelocities()[k]] = u[k];
  return v;
}

double startTolerance(const Solver& solver) {
  return std::max(10.0 * solver.options().errorThreshold, 1e-8);
}

}  // namespace

double estimateHessianBound(const Solver& solver, SolverData& data, std::mt19937_64& rng,
                            const HessianBoundOptions& options) {
  if (solver.explicitConstraints().empty() && !solver.implicitConstraints().empty()) {
    double sq = 0.0;
    bool analytic = true;
    for (const auto& c : solver.implicitConstraints()) {
      const auto b = c->function()->hessianBound();
      if (!b) {
        analytic = false;
        break;
      }
      sq += *b * *b;
    }
    if (analytic) return std::max(std::sqrt(sq), 1e-9);
  }
  const Model& m = solver.model();
  const int nf = solver.reducedSize();
  if (nf == 0 || solver.dimension() == 0) return 1e-9;
  std::normal_distribution<double> normal(0.0, 1.0);
  double best = 0.0;
  Matrix Jp, Jm;
  Vector e;
  for (int s = 0; s < options.samples; ++s) {
    Vector q = randomConfiguration(m, rng);
    Vector qs = q;
    if (solver.solve(data, qs).converged()) q = qs;
    for (int d = 0; d < options.directions; ++d) {
      Vector u(nf);
      for (int k = 0; k < nf; ++k) u[k] = normal(rng);
      u.normalize();
      // ‖J(q ⊕ h u) − J(q ⊖ h u)‖₂ / 2h at h and h/2.
      double quotient[2] = {0.0, 0.0};
      bool empty = false;
      for (int k = 0; k < 2; ++k) {
        const double h = options.step / (k + 1);
        const Vector v = scatterFree(solver, h * u);
        Vector qp = integrate(m, q, v), qm = integrate(m, q, -v);
        solver.substituteExplicit(data, qp);
        solver.reducedJacobian(data, qp, e, Jp);
        solver.substituteExplicit(data, qm);
        solver.reducedJacobian(data, qm, e, Jm);
        const Matrix dJ = (Jp - Jm) / (2.0 * h);
        if (dJ.size() == 0) {
          empty = true;
          break;
        }
        Eigen::JacobiSVD<Matrix, Eigen::HouseholderQRPreconditioner> svd(dJ);
        quotient[k] = svd.singularValues()[0];
      }
      if (empty) continue;
      const double larger = std::max(quotient[0], quotient[1]);
      if (std::abs(quotient[0] - quotient[1]) > larger / 3.0 + 1e-9) continue;
      best = std::max(best, larger);
    }
  }
  return std::max(options.safetyFactor * best, 1e-9);
}

namespace {

ProjectedPath progressiveTowardsEnd(const Solver& solver, SolverData& data, const Vector& q0,
                                    const Vector& q1, const ProjectorOptions& o,
                                    ProjectedPath path) {
  const Model& m = solver.model();
  const double D0 = solver.freeDistance(q0, q1);
  Vector p = q0;
  double D = D0;
  while (D > 0.0) {
    if (static_cast<int>(path.configurations.size()) >= o.maxSamples) {
      path.status = ProjectionStatus::MaxSamples;
      return path;
    }
    const double sigma = solver.smallestSingularValue(data, p);
    const double r = std::isinf(sigma) ? std::numeric_limits<double>::infinity()
                                       : o.radiusFactor * sigma / o.hessianBound;
    if (r < o.minRadius) {
      path.status = ProjectionStatus::Singular;
      return path;
    }
    // Direction towards q1 in the free coordinates (explicit outputs are recomputed).
    Vector w = difference(m, p, q1);
    Vector wf = Vector::Zero(m.nv);
    for (int v : solver.freeVelocities()) wf[v] = w[v];
    double s = std::min(D, r);
    const double minS = std::min(D, o.minRelativeStep * std::min(r, D0));
    bool accepted = false, solverFailed = false;
    Vector qp;
    while (s >= minS && s > 0.0) {
      qp = s >= D ? q1 : integrate(m, p, (s / D) * wf);
      if (!solver.solve(data, qp).converged()) {
        solverFailed = true;
        s *= 0.5;
        continue;
      }
      if (solver.freeDistance(p, qp) > r) {
        s *= 0.5;
        continue;
      }
      accepted = true;
      break;
    }
    if (!accepted) {
      path.status =
          solverFailed ? ProjectionStatus::ProjectionFailed : ProjectionStatus::NotContinuous;
      return path;
    }
    const bool reached = s >= D;  // the sample was q1 itself: qp is its projection
    const double Dn = reached ? 0.0 : solver.freeDistance(qp, q1);
    if (!reached && Dn >= D - 0.5 * minS) {  // no progress towards q1: cannot go on
      path.status = ProjectionStatus::NotContinuous;
      return path;
    }
    path.maxStep = std::max(path.maxStep, solver.freeDistance(p, qp));
    path.configurations.push_back(qp);
    path.parameters.push_back(1.0 - Dn / D0);
    path.radii.push_back(r);
    p = qp;
    D = Dn;
  }
  return path;
}

}  // namespace

ProjectedPath projectProgressive(const Solver& solver, SolverData& data, const Vector& q0,
                                 const Vector& q1, const ProjectorOptions& o) {
  const Model& m = solver.model();
  ProjectedPath path;
  if (!solver.isSatisfied(data, q0, startTolerance(solver))) {
    path.status = ProjectionStatus::InvalidStart;
    return path;
  }
  path.configurations.push_back(q0);
  path.parameters.push_back(0.0);
  const Vector v = difference(m, q0, q1);
  const double L = solver.freeDistance(q0, q1);
  if (L == 0.0) return path;
  if (o.mode == ProgressiveMode::TowardsEnd)
    return progressiveTowardsEnd(solver, data, q0, q1, o, std::move(path));
  auto gamma = [&](double t) { return t >= 1.0 ? q1 : integrate(m, q0, t * v); };
  Vector p = q0;
  double t = 0.0;
  while (t < 1.0) {
    if (static_cast<int>(path.configurations.size()) >= o.maxSamples) {
      path.status = ProjectionStatus::MaxSamples;
      return path;
    }
    const double sigma = solver.smallestSingularValue(data, p);
    const double r = std::isinf(sigma) ? std::numeric_limits<double>::infinity()
                                       : o.radiusFactor * sigma / o.hessianBound;
    if (r < o.minRadius) {
      path.status = ProjectionStatus::Singular;
      return path;
    }
    const double rest = 1.0 - t;
    const double minDt = std::min(o.minRelativeStep, rest);
    double dt = std::isinf(r) ? rest : std::min(rest, (r - solver.freeDistance(p, gamma(t))) / L);
    bool accepted = false, solverFailed = false;
    Vector qp;
    double tn = t;
    while (dt >= minDt) {
      tn = dt >= rest ? 1.0 : t + dt;
      const Vector qs = gamma(tn);
      if (solver.freeDistance(p, qs) > r) {
        dt *= 0.5;
        continue;
      }
      qp = qs;
      if (!solver.solve(data, qp).converged()) {
        solverFailed = true;
        dt *= 0.5;
        continue;
      }
      if (solver.freeDistance(p, qp) > r) {
        dt *= 0.5;
        continue;
      }
      accepted = true;
      break;
    }
    if (!accepted) {
      path.status =
          solverFailed ? ProjectionStatus::ProjectionFailed : ProjectionStatus::NotContinuous;
      return path;
    }
    path.maxStep = std::max(path.maxStep, solver.freeDistance(p, qp));
    path.configurations.push_back(qp);
    path.parameters.push_back(tn);
    path.radii.push_back(r);
    p = qp;
    t = tn;
  }
  return path;
}

ProjectedPath projectDichotomy(const Solver& solver, SolverData& data, const Vector& q0,
                               const Vector& q1, const ProjectorOptions& o) {
  const Model& m = solver.model();
  ProjectedPath path;
  if (!solver.isSatisfied(data, q0, startTolerance(solver))) {
    path.status = ProjectionStatus::InvalidStart;
    return path;
  }
  path.configurations.push_back(q0);
  path.parameters.push_back(0.0);
  const Vector v = difference(m, q0, q1);
  Vector p1 = q1;
  if (!solver.solve(data, p1).converged()) {
    path.status = ProjectionStatus::ProjectionFailed;
    return path;
  }
  std::vector<std::pair<double, Vector>> stack{{1.0, p1}};
  const double minDt = std::ldexp(1.0, -o.maxDepth);
  while (!stack.empty()) {
    if (static_cast<int>(path.configurations.size()) >= o.maxSamples) {
      path.status = ProjectionStatus::MaxSamples;
      return path;
    }
    const Vector& pa = path.configurations.back();
    const double ta = path.parameters.back();
    const auto& [tb, pb] = stack.back();
    const double sigma = solver.smallestSingularValue(data, pa);
    const double r = std::isinf(sigma) ? std::numeric_limits<double>::infinity()
                                       : o.radiusFactor * sigma / o.hessianBound;
    if (r < o.minRadius) {
      path.status = ProjectionStatus::Singular;
      return path;
    }
    const double d = solver.freeDistance(pa, pb);
    if (d <= r) {
      path.maxStep = std::max(path.maxStep, d);
      path.radii.push_back(r);
      path.parameters.push_back(tb);
      path.configurations.push_back(pb);
      stack.pop_back();
      continue;
    }
    if (tb - ta <= minDt) {
      path.status = ProjectionStatus::NotContinuous;
      return path;
    }
    const double tm = 0.5 * (ta + tb);
    Vector pm = integrate(m, q0, tm * v);
    if (!solver.solve(data, pm).converged()) {
      path.status = ProjectionStatus::ProjectionFailed;
      return path;
    }
    stack.emplace_back(tm, std::move(pm));
  }
  return path;
}

ProjectedPath projectPointwise(const Solver& solver, SolverData& data, const Vector& q0,
                               const Vector& q1, const ProjectorOptions& o) {
  const Model& m = solver.model();
  ProjectedPath path;
  const Vector v = difference(m, q0, q1);
  const double L = solver.freeDistance(q0, q1);
  const int n = std::max(1, static_cast<int>(std::ceil(L / o.pointwiseStep)));
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    Vector q = i == n ? q1 : integrate(m, q0, t * v);
    if (!solver.solve(data, q).converged()) {
      path.status = ProjectionStatus::ProjectionFailed;
      return path;
    }
    if (!path.configurations.empty())
      path.maxStep = std::max(path.maxStep, solver.freeDistance(path.configurations.back(), q));
    path.configurations.push_back(q);
    path.parameters.push_back(t);
  }
  return path;
}

}  // namespace afford
