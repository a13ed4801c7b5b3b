// libFuzzer target: the controller's parameter path as a remote peer drives it: raw
// adaptarm/param_request bytes -> cdr_decode<ParamRequest> -> Controller::parameters().set on the
// paper's RBF-SMC, then one control step. The decoder must reject bad bytes, the registry must
// refuse bad values (SPEC §11) — so the step after an accepted change must still give a finite,
// clamped torque. A crash, a sanitizer report, an exception or a non-finite torque is a finding.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <memory>

#include "adaptarm/config/run_config.hpp"
#include "adaptarm/controller/controller.hpp"
#include "adaptarm/transport/cdr.hpp"
#include "adaptarm/transport/messages.hpp"

namespace {

std::unique_ptr<adaptarm::controller::Controller> make_paper_controller() {
  // The paper run's controller: rbf_smc.yaml with the paper's gains, resolved for the paper arm.
  const auto run = adaptarm::config::load_run_config(std::string(ADAPTARM_CONFIG_DIR) + "/runs/paper_nominal.yaml");
  return adaptarm::controller::make_controller(run.controller, 2);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace adaptarm;
  msg::ParamRequest request;
  if (!transport::cdr_decode(data, size, request)) return 0;
  // A fresh controller per input keeps runs reproducible (no state carried between inputs).
  auto controller = make_paper_controller();
  controller->parameters().set(request.name, request.values);
  Eigen::VectorXd q(2), qd(2), tau(2);
  q << 0.1, -0.1;
  qd << 0.0, 0.0;
  controller::Reference ref;
  ref.q = Eigen::VectorXd::Constant(2, 0.2);
  ref.qd = Eigen::VectorXd::Zero(2);
  ref.qdd = Eigen::VectorXd::Zero(2);
  if (controller->step(0.0, q, qd, ref, 1e-3, tau) == controller::StepStatus::Ok && !tau.allFinite()) {
    std::fprintf(stderr, "accepted parameter '%s' gives a non-finite torque\n", request.name.c_str());
    std::abort();
  }
  return 0;
}
