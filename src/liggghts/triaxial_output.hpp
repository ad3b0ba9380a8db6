#pragma once
// The triaxial deck's outputs (liggghts/triaxial_deck.hpp) to a TriaxialResult: pure text to
// data. The series runs from the isotropic state (its log line) through the loading rows to
// the first row at loading_strain, as the native run samples it; strains and stresses are
// defined as there (core/triaxial.hpp). The largest overlap is the largest grain-grain overlap
// of any row over the smallest radius of the start, a bound on the native run's ratio (which
// divides by each pair's smaller radius).
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/triaxial.hpp"

namespace graincal::liggghts {

struct TriaxialOutputs {
  std::vector<double> isotropic;                // the GRAINCAL_TRIAXIAL_ISOTROPIC row
  std::vector<std::vector<double>> loading;     // kTriaxialSeriesFile's rows
  std::string log_name, series_name;            // for the messages
};

// The isotropic row from the deck's log: an engine_error when the log says the walls found no
// equilibrium, a parse error when the row is missing or malformed.
Expected<std::vector<double>> triaxial_isotropic_row(const std::string& log_text, const std::string& log_name);

Expected<TriaxialResult> triaxial_result_from_outputs(const TriaxialTest& test, const TriaxialPacking& start,
                                                      const TriaxialOutputs& outputs);

}  // namespace graincal::liggghts
