// `freeflight kinematics CASE`: the wing kinematics export.
#pragma once

#include <string>

#include "freeflight/config/case_config.hpp"
#include "freeflight/config/derived.hpp"

namespace freeflight::app {

/// Writes the scheduled wing kinematics of a flier case to OUTPUT/kinematics.csv. Returns 0.
int export_kinematics(const config::CaseConfig& c, const config::Derived& d, const std::string& out_dir);

}  // namespace freeflight::app
