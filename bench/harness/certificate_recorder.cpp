#include "bench/harness/certificate_recorder.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "scenes/check.hpp"

namespace rappids {

CertificateRecorder::CertificateRecorder(double path_spacing_s) : spacing_s_(path_spacing_s) {
  check::positive("CertificateRecorder.path_spacing_s", path_spacing_s);
}

void CertificateRecorder::on_frame(const FrameEvent& e) {
  if (path_.empty()) path_.emplace_back(e.t_s, e.truth.p_W);
  if (keeper_.on_frame(e)) last_frame_ = keeper_.latest();
  else last_frame_ = frame_of(e);
}

void CertificateRecorder::on_physics_step(const PhysicsStepEvent& e) {
  if (path_.empty()) path_.emplace_back(e.t_prev_s, e.p_prev_W);
  last_t_ = e.t_s;
  last_p_ = e.truth.p_W;
  if (e.t_s - path_.back().first >= spacing_s_ - 1e-12) path_.emplace_back(e.t_s, e.truth.p_W);
}

void CertificateRecorder::on_end(const EndEvent& e) {
  contact_ = e.contact;
  // The path ends at the contact (found inside the last step), else at the last step.
  const double t_end = e.contact ? e.contact->t_s : last_t_;
  const Eigen::Vector3d p_end = e.contact ? e.contact->p_W : last_p_;
  while (path_.size() > 1 && path_.back().first > t_end) path_.pop_back();
  if (path_.empty() || t_end > path_.back().first) path_.emplace_back(t_end, p_end);
  if (e.tracked) tracked_ = *e.tracked;
  end_certificate_.reset();
  if (const CertifyingFrame* c = e.tracked ? keeper_.certificate_of(*e.tracked) : nullptr) end_certificate_ = *c;
}

}  // namespace rappids
