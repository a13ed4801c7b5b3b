#pragma once
/// @file
/// The controller's live parameters are the common registry (adaptarm/common/parameters.hpp):
/// estimators declare theirs in it (Estimator::declare_parameters). These names let the
/// controller, and the nodes that still spell it so, say ParameterRegistry without common::.
#include "adaptarm/common/parameters.hpp"

namespace adaptarm::controller {
using common::Constraint;
using common::format_values;
using common::ParameterRegistry;
using common::ParameterResult;
using common::ParameterSpec;
using common::ParameterType;
using common::ParameterValue;
}  // namespace adaptarm::controller
