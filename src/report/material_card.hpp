#pragma once
// The calibrated material of a fit, beside result.json: the job's material with the fitted
// values, as a material file that load_material_file reads unchanged, and as a LIGGGHTS
// include file of its contact properties.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/scenario.hpp"
#include "study/calibration.hpp"

namespace graincal {

inline constexpr const char* kMaterialCardFile = "material_calibrated.toml";
inline constexpr const char* kMaterialIncludeFile = "material_calibrated.liggghts";

// A material file's text: `comments` are the lines of the header (without '#'),
// `field_comments` a comment per field, keyed by its target name ("particle.shear_modulus_pa").
// Numbers are printed as the shortest text that reads back to the same double; the source
// is a multi-line basic string with quotes, backslashes and control characters escaped.
std::string material_toml(const MaterialSet& material, const std::vector<std::string>& comments = {},
                          const std::map<std::string, std::string>& field_comments = {});

// The job's material (that of its tests) with the fitted values applied through the free
// parameters' targets; targets outside the material (compliance, plasticity, cohesion) are
// left out of it.
MaterialSet calibrated_material(const CalibrationJob& job, const CalibrationResult& result);

// "Calibrated by graincal <version> (<commit>) from job <file> (<name>), tests <name>
// (<measurement>)..., on <utc_time>; fitted: <name> = <value> [<lo>, <hi>], ...".
std::string calibration_provenance(const CalibrationJob& job, const CalibrationResult& result,
                                   const std::string& utc_time);

// material_calibrated.toml: the calibrated material, its source followed by the provenance,
// each fitted field commented with its 95 % interval (and NOT PINNED: <reason> where the
// fit could not pin it), the fitted values of scenario targets listed in the header.
std::string material_card_toml(const CalibrationJob& job, const CalibrationResult& result, const std::string& utc_time);

// material_calibrated.liggghts: the `fix property/global` lines of the calibrated material
// (liggghts::material_property_lines, the decks' very lines) after comments that say which
// pair style, walls and atom types they go with.
std::string material_card_liggghts(const CalibrationJob& job, const CalibrationResult& result,
                                   const std::string& utc_time);

// A job's or measurement's path as the provenance names it: absolute (against the working
// folder, which the files were loaded from) and normal.
std::string provenance_path(const std::filesystem::path& path);

// The time now as "YYYY-MM-DDTHH:MM:SSZ".
std::string utc_time_now();

}  // namespace graincal
