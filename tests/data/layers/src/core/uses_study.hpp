#pragma once
// A planted layer violation for the `layers.planted_violation` test: core may not include study.
#include "core/scenario.hpp"
#include "study/calibration.hpp"
