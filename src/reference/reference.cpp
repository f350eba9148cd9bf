#include "uvtrack/reference/reference.hpp"

#include <cmath>

#include "uvtrack/common/error.hpp"
#include "uvtrack/math/rotations.hpp"

namespace uvtrack::reference {

void AttitudeFromVelocity(const std::array<Vector3, 5>& p, std::array<Vector3, 3>* att) {
  const double a = p[1].x(), b = p[1].y(), c = p[1].z();
  const double ad = p[2].x(), bd = p[2].y(), cd = p[2].z();
  const double add = p[3].x(), bdd = p[3].y(), cdd = p[3].z();
  Vector3 th = Vector3::Zero(), thd = Vector3::Zero(), thdd = Vector3::Zero();
  const double D = a * a + b * b;
  constexpr double kEps = 1e-12;
  if (D > kEps) {
    // psi = atan2(y', x')
    th[2] = std::atan2(b, a);
    const double N = a * bd - b * ad;
    const double Nd = a * bdd - b * add;
    const double Dd = 2.0 * (a * ad + b * bd);
    thd[2] = N / D;
    thdd[2] = (Nd * D - N * Dd) / (D * D);
    // theta = -atan2(z', h), h = sqrt(x'^2 + y'^2)
    const double h = std::sqrt(D);
    const double hd = (a * ad + b * bd) / h;
    const double hdd = ((ad * ad + a * add + bd * bd + b * bdd) * h - (a * ad + b * bd) * hd) / (h * h);
    const double D2 = h * h + c * c;
    const double N2 = h * cd - c * hd;
    const double N2d = h * cdd - c * hdd;
    const double D2d = 2.0 * (h * hd + c * cd);
    th[1] = -std::atan2(c, h);
    thd[1] = -N2 / D2;
    thdd[1] = -(N2d * D2 - N2 * D2d) / (D2 * D2);
  } else if (std::abs(c) > kEps) {
    // Vertical motion: psi is undefined (held at 0); pitch stays 1e-2 rad inside the singularity guard.
    th[1] = c > 0 ? -math::kPi / 2 + 1e-2 : math::kPi / 2 - 1e-2;
  }
  (*att)[0] = th;
  (*att)[1] = thd;
  (*att)[2] = thdd;
}

void CompleteSample(ReferenceSample* s) {
  const Vector3 rpy = s->eta.tail<3>();
  const Vector3 rpy_d = s->eta_dot.tail<3>();
  const Matrix3 R = math::RotationFromEuler(rpy);
  s->q_ND = math::QuaternionFromEuler(rpy);
  const double phi = rpy[0], th = rpy[1];
  const Matrix3 Ti = math::EulerRateMatrixInverse(phi, th);
  const Vector3 w = Ti * rpy_d;
  const Vector3 v = R.transpose() * s->eta_dot.head<3>();
  s->nu.head<3>() = v;
  s->nu.tail<3>() = w;
  const double cphi = std::cos(phi), sphi = std::sin(phi), cth = std::cos(th), sth = std::sin(th);
  const double phid = rpy_d[0], thd = rpy_d[1];
  Matrix3 Tid;
  Tid << 0.0, 0.0, -cth * thd,                                    //
      0.0, -sphi * phid, -sth * thd * sphi + cth * cphi * phid,    //
      0.0, -cphi * phid, -sth * thd * cphi - cth * sphi * phid;
  s->nu_dot.head<3>() = -w.cross(v) + R.transpose() * s->eta_ddot.head<3>();
  s->nu_dot.tail<3>() = Tid * rpy_d + Ti * s->eta_ddot.tail<3>();
}

ReferenceGenerator::ReferenceGenerator(std::vector<Stage> stages, AttitudeMode mode, Vector3 fixed_attitude)
    : stages_(std::move(stages)), mode_(mode), fixed_attitude_(fixed_attitude) {
  if (stages_.empty()) throw Error("reference: at least one stage is required");
  for (std::size_t i = 0; i < stages_.size(); ++i) {
    const Stage& s = stages_[i];
    const std::string which = "reference stage " + std::to_string(i) + ": ";
    if (!s.trajectory) throw Error(which + "has no trajectory");
    if (!(s.end_time > 0.0)) throw Error(which + "end_time must be > 0 s");
    if (!(s.end_radius >= 0.0)) throw Error(which + "end_radius must be >= 0 m");
    if (!(s.end_depth >= 0.0) || !std::isfinite(s.end_depth)) throw Error(which + "end_depth must be finite and >= 0 m");
    if (s.end_radius > 0.0 && s.end_depth > 0.0) throw Error(which + "give end_radius or end_depth, not both");
    if (s.relative && i == 0) throw Error(which + "the first stage cannot be relative (there is no previous stage)");
    if (i + 1 < stages_.size() && s.end_time >= 1e299 && !(s.end_depth > 0.0)) {
      throw Error(which + "every stage but the last needs a finite end_time (with end_radius: the local time of "
                          "its end point) or an end_depth");
    }
  }
}

ReferenceGenerator::ReferenceGenerator(std::shared_ptr<const Trajectory> single, AttitudeMode mode,
                                       Vector3 fixed_attitude)
    : ReferenceGenerator(std::vector<Stage>{Stage{std::move(single), 1e300, 0.0, 0.0, false}}, mode, fixed_attitude) {}

ReferenceGenerator::ReferenceGenerator(std::shared_ptr<const Guidance> guidance)
    : guidance_(std::move(guidance)), mode_(AttitudeMode::kTrajectory), fixed_attitude_(Vector3::Zero()) {
  if (!guidance_) throw Error("reference: the guidance is null");
}

void ReferenceGenerator::Update(double t, const Vector3& p_N, ReferenceState* s) const {
  if (guidance_) {
    guidance_->Update(t, p_N, &s->guidance);
    s->stage = s->guidance.leg;
    return;
  }
  while (s->stage + 1 < num_stages()) {
    const Stage& st = stages_[s->stage];
    const bool timed_out = t - s->stage_start >= st.end_time;
    bool arrived = false;
    if (st.end_radius > 0.0) {
      TrajectoryPoint end;
      st.trajectory->Evaluate(st.end_time, &end);
      arrived = (end.p[0] - p_N).norm() < st.end_radius;
    } else if (st.end_depth > 0.0) {
      arrived = p_N.z() >= st.end_depth || timed_out;
    } else {
      arrived = timed_out;
    }
    if (!arrived) break;
    // A time stage ends exactly at its end_time; an event (arrival, depth) at the Update's t.
    const bool event = st.end_radius > 0.0 || (st.end_depth > 0.0 && !timed_out);
    const double next_start = event ? t : s->stage_start + st.end_time;
    if (stages_[s->stage + 1].relative) {
      TrajectoryPoint end;
      st.trajectory->Evaluate(next_start - s->stage_start, &end);
      s->offset += end.p[0];  // the previous stage's reference position at its end
    } else {
      s->offset.setZero();
    }
    s->stage_start = next_start;
    ++s->stage;
  }
}

void ReferenceGenerator::Sample(double t, const ReferenceState& s, ReferenceSample* out) const {
  if (guidance_) {
    guidance_->Sample(t, s.guidance, out);
    return;
  }
  const Stage& st = stages_[s.stage];
  TrajectoryPoint tp;
  st.trajectory->Evaluate(t - s.stage_start, &tp);
  out->stage = s.stage;
  out->eta.head<3>() = tp.p[0] + s.offset;
  out->eta_dot.head<3>() = tp.p[1];
  out->eta_ddot.head<3>() = tp.p[2];
  out->p_dddot = tp.p[3];
  out->p_ddddot = tp.p[4];
  switch (mode_) {
    case AttitudeMode::kTrajectory:
      if (tp.has_attitude) {
        out->eta.tail<3>() = tp.att[0];
        out->eta_dot.tail<3>() = tp.att[1];
        out->eta_ddot.tail<3>() = tp.att[2];
      } else {
        out->eta.tail<3>().setZero();
        out->eta_dot.tail<3>().setZero();
        out->eta_ddot.tail<3>().setZero();
      }
      break;
    case AttitudeMode::kFixed:
      out->eta.tail<3>() = fixed_attitude_;
      out->eta_dot.tail<3>().setZero();
      out->eta_ddot.tail<3>().setZero();
      break;
    case AttitudeMode::kFromVelocity:
    case AttitudeMode::kHeadingFromVelocity: {
      std::array<Vector3, 3> att;
      AttitudeFromVelocity(tp.p, &att);
      if (mode_ == AttitudeMode::kHeadingFromVelocity) {
        for (auto& a : att) a.head<2>().setZero();
      }
      out->eta.tail<3>() = att[0];
      out->eta_dot.tail<3>() = att[1];
      out->eta_ddot.tail<3>() = att[2];
      break;
    }
  }
  CompleteSample(out);
}

}  // namespace uvtrack::reference
