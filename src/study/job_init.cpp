#include "study/job_init.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.hpp"
#include "core/text_file.hpp"
#include "evaluate/checks.hpp"
#include "io/config.hpp"
#include "io/instron.hpp"
#include "io/lab_header.hpp"

namespace graincal {
namespace fs = std::filesystem;
namespace {

// Values go out in the units a lab reads, as the quantity strings io/units accepts.
std::string mm(double m) { return fmt::format("\"{:g} mm\"", m * 1e3); }
std::string mm_per_min(double m_s) { return fmt::format("\"{:g} mm/min\"", m_s * 6e4); }
std::string newton(double n) { return fmt::format("\"{:g} N\"", n); }
std::string gram(double kg) { return fmt::format("\"{:g} g\"", kg * 1e3); }
std::string mpa(double pa) { return fmt::format("\"{:g} MPa\"", pa * 1e-6); }

// A TOML basic string: quotes, backslashes and control characters escaped.
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      out += fmt::format("\\u{:04x}", static_cast<int>(c));
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string relative_to(const fs::path& file, const fs::path& folder) {
  return fs::relative(fs::absolute(file), fs::absolute(folder)).generic_string();
}

std::string join_numbers(const std::vector<double>& values, const std::function<std::string(double)>& format) {
  std::string out;
  for (double v : values) out += (out.empty() ? "" : ", ") + format(v);
  return out;
}

}  // namespace

fs::path resolve_material(const std::string& name) {
  if (fs::exists(name)) return name;
  const fs::path bundled = fs::path(GRAINCAL_SOURCE_DIR) / "data" / "materials" / (name + ".toml");
  if (fs::exists(bundled)) return bundled;
  std::vector<std::string> known;
  for (const auto& entry : fs::directory_iterator(bundled.parent_path()))
    if (entry.path().extension() == ".toml") known.push_back(entry.path().stem().string());
  std::sort(known.begin(), known.end());
  throw ConfigError(fmt::format("--material '{}': no such file, and no data/materials/{}.toml (bundled: {})", name, name,
                                fmt::join(known, ", ")));
}

JobInit init_job(const JobInitOptions& o) {
  if (o.measurements.empty()) throw ConfigError("calib init: give the lot's Bluehill exports, one file per specimen");
  if (o.radius_m.empty())
    throw ConfigError("calib init: give the grain sizes with --radius-mm (equal-volume sphere radii): the exports say "
                      "nothing of them");
  if (!o.mass_fraction.empty() && o.mass_fraction.size() != o.radius_m.size())
    throw ConfigError(fmt::format("calib init: --mass-fraction gives {} values for {} radii", o.mass_fraction.size(),
                                  o.radius_m.size()));
  if (!o.fill_masses.empty() && o.fill_masses.size() != o.measurements.size())
    throw ConfigError(fmt::format("calib init: --fill-mass gives {} masses for {} exports (one per export, in their order)",
                                  o.fill_masses.size(), o.measurements.size()));
  std::vector<LabHeader> headers;
  std::vector<Curve> curves;
  for (std::size_t k = 0; k < o.measurements.size(); ++k) {
    InstronData data = read_instron_csv(o.measurements[k]);
    add_command_line_header(data, o.header_lines);
    if (!o.fill_masses.empty()) add_command_line_header(data, {"Fill mass=" + o.fill_masses[k]});
    headers.push_back(read_lab_header(data, true));
    curves.push_back(std::move(data.curve));
  }
  check_same_lot(headers);
  // Raw-data exports carry no method: the test speed, load limit and unload end from the curves.
  const std::vector<std::string> from_curves = fill_from_curves(headers, curves);
  const LabHeader& lot = headers.front();

  const fs::path material_file = resolve_material(o.material);
  const MaterialSet material = load_material_file(material_file);
  const fs::path job_dir = o.job_file.parent_path().empty() ? fs::path(".") : o.job_file.parent_path();
  const std::string name = o.name.empty() ? file_safe_name(material.name + "-" + o.measurements.front().stem().string()) : o.name;

  JobInit init;
  init.notes = from_curves;
  const double fill_height_m = lot.fill_height_m->value_si;
  const double height_m = lot.cylinder_height_m ? lot.cylinder_height_m->value_si : fill_height_m;
  if (!lot.cylinder_height_m)
    init.notes.push_back(fmt::format("the exports give no cylinder height: the job takes the fill height, {} (a bed "
                                     "levelled at the rim); set [apparatus] height_m if your cylinder is taller",
                                     mm(fill_height_m)));
  if (height_m < fill_height_m)
    throw ConfigError(fmt::format("{}:{}: field '{}': the cylinder is lower than the fill height {}", lot.file.string(),
                                  lot.cylinder_height_m->line, lot.cylinder_height_m->label, mm(fill_height_m)));

  // The speed-ups of the quasi-static check: the bed at its fill height under the peak and
  // the preload stress reaches kInitInertialNumber.
  Scenario bed;
  bed.material = material;
  bed.apparatus.diameter_m = lot.diameter_m->value_si;
  bed.apparatus.height_m = height_m;
  bed.apparatus.fill_height_m = fill_height_m;
  bed.sizes.radius_m = o.radius_m;
  bed.sizes.mass_fraction = o.mass_fraction.empty() ? std::vector<double>(o.radius_m.size(), 1.0) : o.mass_fraction;
  double total = 0;
  for (double f : bed.sizes.mass_fraction) total += f;
  for (double& f : bed.sizes.mass_fraction) f /= total;
  const double area = std::numbers::pi * std::pow(bed.apparatus.diameter_m / 2, 2);
  const double test_speed = lot.test_speed_m_s->value_si;
  const double preload_speed = lot.preload_speed_m_s ? lot.preload_speed_m_s->value_si : test_speed;
  const double unloading_speed = lot.unloading_speed_m_s ? lot.unloading_speed_m_s->value_si : test_speed;
  const double piston_speedup =
      quasi_static_speedup(bed, std::max(test_speed, unloading_speed), lot.load_limit_n->value_si / area, kInitInertialNumber);
  const double preload_speedup =
      quasi_static_speedup(bed, preload_speed, lot.preload_force_n->value_si / area, kInitInertialNumber);
  if (!lot.preload_speed_m_s) init.notes.push_back("the exports give no preload speed: the job takes the test speed");
  if (o.blank_test.empty())
    init.notes.push_back("no blank test (--blank): the frame's compliance stays in the curves; a blank run of the piston "
                         "on the empty base, named by [apparatus] blank_test, takes it out");

  const double shear_modulus = material.particle.shear_modulus_pa;
  const double friction = std::clamp(material.particle_particle.static_friction, 0.1, 1.0);
  if (o.fill != "mass" && o.fill != "levelled")
    throw ConfigError("--fill: '" + o.fill + "' is not a fill method (mass or levelled)");
  const bool levelled = o.fill == "levelled";
  init.notes.push_back(
      levelled ? fmt::format("the lab levelled each bed at the fill height (--fill levelled): graincal pours the cylinder "
                             "full and cuts the bed at {}, and each specimen's weighed mass gives its bulk density (weighed_mass_kg); a fill "
                             "by the weighed mass (--fill mass) leaves a poured top about a grain above a levelled one",
                             mm(fill_height_m))
               : "graincal pours each specimen's weighed mass from above the bed ([numerics.fill]); if your lab levels "
                 "the bed at the fill height, --fill levelled says so; if it fills another way (funnel, height, rate), "
                 "describe it there, and run `calib diagnose` if the fit's plot misses the seating or the unloading");
  // Levelled specimens are one scenario: each packing seed's run serves them all (the cache).
  const std::size_t runs = levelled ? 2 : 2 * o.measurements.size();
  init.notes.push_back(fmt::format("each evaluation runs {} simulations ({} x 2 packing seeds); run `calib run` on one "
                                   "first to see its time and its checks, and `calib ratecheck` for faster speed-ups",
                                   runs, levelled ? "one levelled bed" : fmt::format("{} specimens", o.measurements.size())));

  std::string t;
  t += fmt::format("# Calibration job written by `calib init` from {} Bluehill export(s) of one lot.\n", o.measurements.size());
  t += "# Quantities are in the units of the exports; any unit of docs/job-reference.md (\"Units\") works.\n";
  t += "#\n# Look at before fitting:\n";
  for (const auto& note : init.notes) t += fmt::format("# - {}\n", note);
  t += fmt::format("name = {}\n", quoted(name));
  t += "engine = \"liggghts\"\n";
  t += "parallel_runs = 2\n";
  t += fmt::format("run_dir = {}\n", quoted("runs/" + name));
  t += fmt::format("material = {}\n", quoted(relative_to(material_file, job_dir)));
  t += "\n[apparatus]\ntype = \"cylinder_oedometer\"\n";
  t += fmt::format("diameter_m = {}          # {}\n", mm(lot.diameter_m->value_si),
                   lot.diameter_m->line ? fmt::format("{}: '{}'", lot.file.filename().string(), lot.diameter_m->label)
                                        : fmt::format("--header '{}'", lot.diameter_m->label));
  t += fmt::format("height_m = {}{}\n", mm(height_m), lot.cylinder_height_m ? "" : "            # = the fill height (no cylinder height in the exports)");
  t += fmt::format("fill_height_m = {}\n", mm(fill_height_m));
  if (!o.blank_test.empty())
    t += fmt::format("blank_test = {}           # its frame travel is subtracted from every test\n",
                     quoted(relative_to(o.blank_test, job_dir)));
  t += "\n[protocol]\n";
  t += fmt::format("preload_force_n = {}\n", newton(lot.preload_force_n->value_si));
  t += fmt::format("preload_speed_m_s = {}\n", mm_per_min(preload_speed));
  const auto curve_note = [](const std::optional<HeaderQuantity>& q) { return q->line == 0 && q->label == kFromCurvesLabel ? " (from the curves)" : ""; };
  t += fmt::format("target_force_n = {}        # the load limit{}\n", newton(lot.load_limit_n->value_si), curve_note(lot.load_limit_n));
  t += fmt::format("loading_speed_m_s = {}{}\n", mm_per_min(test_speed), *curve_note(lot.test_speed_m_s) ? "   # from the curves" : "");
  t += fmt::format("unloading_speed_m_s = {}\n", mm_per_min(unloading_speed));
  t += fmt::format("end_force_n = {}             # the unload end{}\n", newton(lot.unload_end_n->value_si), curve_note(lot.unload_end_n));
  t += "\n[particles]\n# Equal-volume sphere radii of the grain (from calib init --radius-mm).\n";
  t += "distribution = \"discrete\"\n";
  t += fmt::format("radius_m = [{}]\n", join_numbers(o.radius_m, mm));
  t += fmt::format("mass_fraction = [{}]\n", join_numbers(bed.sizes.mass_fraction, [](double f) { return fmt::format("{:g}", f); }));
  t += "\n[numerics]\n";
  t += "packing_seeds = [1, 2]            # two fills per specimen: the mean curve and the packing-noise band\n";
  t += fmt::format("# Speed-ups from the quasi-static check: inertial number {:g} at the load limit and at the preload\n"
                   "# (the limit is {:g}); result.json's checks report the value each run reached.\n",
                   kInitInertialNumber, kMaxInertialNumber);
  t += fmt::format("piston_speedup = {:g}\n", piston_speedup);
  t += fmt::format("preload_speedup = {:g}\n", preload_speedup);
  // Up to the first contact the piston moves at the loading speed: no force, nothing measured.
  if (const double approach = piston_speedup * test_speed / (preload_speedup * preload_speed); approach > 1)
    t += fmt::format("approach_speedup = {:.3g}           # until the first contact: the loading speed\n", approach);
  t += "wall_time_limit_s = 3600\n";
  // The lab's grains filled the cylinder with their own parameters; a bed filled by each
  // candidate is a new packing per run, which the regression search averages (below).
  t += "\n[numerics.fill]\nfill_with_reference_material = false   # each candidate pours its own bed, as the lab's grains did\n";
  for (std::size_t k = 0; k < headers.size(); ++k) {
    const LabHeader& h = headers[k];
    t += fmt::format("\n[[test]]\nname = {}\nmeasurement = {}\n", quoted(file_safe_name(o.measurements[k].stem().string())),
                     quoted(relative_to(o.measurements[k], job_dir)));
    const std::string mass_source = h.fill_mass_kg->line          ? fmt::format("'{}'", h.fill_mass_kg->label)
                                    : o.fill_masses.empty() ? fmt::format("--header '{}'", h.fill_mass_kg->label)
                                                            : std::string("--fill-mass");
    if (levelled)
      t += fmt::format("weighed_mass_kg = {}   # {}: the levelled bed's bulk density, which `calib diagnose` compares\n",
                       gram(h.fill_mass_kg->value_si), mass_source);
    else
      t += fmt::format("sample_mass_kg = {}        # {}\n", gram(h.fill_mass_kg->value_si), mass_source);
  }
  t += fmt::format("\n# Bounds: a factor 5 either side of the material's shear modulus ({}), friction 0.1 to 1.\n",
                   mpa(shear_modulus));
  t += fmt::format("[[free]]\nname = \"shear_modulus_pa\"\nlower = {}\nupper = {}\nscale = \"log\"\nstart = {}\n",
                   mpa(shear_modulus / 5), mpa(shear_modulus * 5), mpa(shear_modulus));
  t += fmt::format("\n[[free]]\nname = \"static_friction\"\nlower = 0.1\nupper = 1.0\nstart = {:g}\n", friction);
  // docs/decisions/0011: on the full-size lot, G within 5 % on three lots of lab seeds in 11 min.
  t += "\n[optimizer]\n# Every run is a new packing: the regression search fits a model to every run near its centre\n"
       "# instead of differencing two runs.\nalgorithm = \"regression\"\nmax_evaluations = 28\n";
  init.job_text = t;
  return init;
}

}  // namespace graincal
