#pragma once
// `calib init`: a calibration job written from a lot's Bluehill exports. The headers give the
// apparatus, the protocol and each specimen's fill mass (io/lab_header); the material gives
// the grain and the bounds of the free parameters; the quasi-static check gives the speed-ups.
#include <filesystem>
#include <string>
#include <vector>

namespace graincal {

struct JobInitOptions {
  std::vector<std::filesystem::path> measurements;  // one Bluehill export per specimen
  std::string material;                  // a file, or a name under data/materials ("sunflower")
  std::filesystem::path job_file;        // where the job will be written (paths are relative to it)
  std::string name;                      // the job's name; empty: "<material>-<first file's stem>"
  std::vector<double> radius_m;          // the grain sizes (equal-volume sphere radii)
  std::vector<double> mass_fraction;     // one per radius; empty: equal fractions
  std::filesystem::path blank_test;      // the machine's blank run (piston on the empty base); empty: none
  // How the lab filled: "mass" (each specimen's weighed mass poured in; the default) or
  // "levelled" (filled and levelled at the fill height; the weighed mass is its outcome).
  std::string fill = "mass";
  // What the exports' headers lack, as `calib init` takes it: header lines for every export
  // ("Fill height=80 mm"), and one fill mass per export in their order ("262.4 g").
  std::vector<std::string> header_lines;
  std::vector<std::string> fill_masses;
};

struct JobInit {
  std::string job_text;            // the commented TOML job
  std::vector<std::string> notes;  // what the user should look at, also in the job's comments
};

// Inertial number at the peak that the written speed-ups aim at: a third of the quasi-static
// limit 1e-3, the margin of the bundled example (3.5e-4 at its peak).
inline constexpr double kInitInertialNumber = 3e-4;

// Reads every export's header, checks they are one lot, and writes the job. Throws ConfigError
// naming the file and field that is missing or disagrees.
JobInit init_job(const JobInitOptions& options);

// The material file `name` stands for: an existing path, else data/materials/<name>.toml.
std::filesystem::path resolve_material(const std::string& name);

}  // namespace graincal
