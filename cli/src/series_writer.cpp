#include "series_writer.hpp"

#include <charconv>
#include <stdexcept>

namespace adaptarm::cli {
namespace {

/// The shortest text that reads back as exactly `v`: the series compares bit for bit with a
/// recording (sim --from) and stays as short as %g for round numbers.
void put(std::ofstream& out, double v) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, v).ptr;
  out.write(text, end - text);
}

}  // namespace

SeriesWriter::SeriesWriter(const std::string& path, int dof) : out_(path), dof_(dof) {
  if (!out_) throw std::runtime_error(path + ": cannot open for writing");
  out_ << "t";
  for (const char* name : {"q", "qd", "q_des", "e", "tau", "s"}) {
    for (int i = 1; i <= dof; ++i) out_ << ',' << name << i;
  }
  out_ << ",lyapunov,m_hat_norm,c_hat_norm,g_hat_norm,m_norm,c_norm,g_norm\n";
}

void SeriesWriter::write(const sim::StepView& v) {
  const auto& tel = v.controller.controller().telemetry();
  const auto truth = v.plant.truth();
  put(out_, v.t);
  for (const Eigen::VectorXd* x : {&v.plant.q(), &v.plant.qd(), &v.controller.reference().q, &tel.e, &v.tau, &tel.s}) {
    for (int i = 0; i < dof_; ++i) {
      out_ << ',';
      put(out_, (*x)[i]);
    }
  }
  for (const double x : {tel.lyapunov, tel.model_norms.mass, tel.model_norms.coriolis, tel.model_norms.gravity,
                         truth.mass_norm, truth.coriolis_norm, truth.gravity_norm}) {
    out_ << ',';
    put(out_, x);
  }
  out_ << '\n';
}

}  // namespace adaptarm::cli
