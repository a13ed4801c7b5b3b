#include "series_writer.hpp"

#include <stdexcept>

namespace adaptarm::cli {

SeriesWriter::SeriesWriter(const std::string& path, int dof) : out_(path), dof_(dof) {
  if (!out_) throw std::runtime_error(path + ": cannot open for writing");
  out_ << "t";
  for (const char* name : {"q", "qd", "q_des", "e", "tau", "s"}) {
    for (int i = 1; i <= dof; ++i) out_ << ',' << name << i;
  }
  out_ << ",lyapunov,m_hat_norm,c_hat_norm,g_hat_norm,m_norm,c_norm,g_norm\n";
  out_.precision(10);
}

void SeriesWriter::write(const sim::StepView& v) {
  const auto& tel = v.controller.controller().telemetry();
  const auto truth = v.plant.truth();
  out_ << v.t;
  for (const Eigen::VectorXd* x : {&v.plant.q(), &v.plant.qd(), &v.controller.reference().q, &tel.e, &v.tau, &tel.s}) {
    for (int i = 0; i < dof_; ++i) out_ << ',' << (*x)[i];
  }
  out_ << ',' << tel.lyapunov << ',' << tel.model_norms.mass << ',' << tel.model_norms.coriolis << ','
       << tel.model_norms.gravity << ',' << truth.mass_norm << ',' << truth.coriolis_norm << ','
       << truth.gravity_norm << '\n';
}

}  // namespace adaptarm::cli
