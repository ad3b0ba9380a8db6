#include "report/rev_plots.hpp"

#include <fmt/format.h>

#include "report/plot.hpp"

namespace graincal {
namespace fs = std::filesystem;
namespace {

std::string header(const fs::path& png, const std::string& size) { return gnuplot_csv_png_header(png, size); }

// One colour per thickness (gnuplot's line types 1..), the seeds of a thickness alike; x and y
// are gnuplot expressions of the curve CSV's columns (branch, strain, sigma_z, lateral x, y).
std::string curve_plot(const RevStudy& s, const std::string& x, const std::string& y) {
  std::string plot = "plot ";
  bool first = true;
  for (std::size_t t = 0; t < s.job.thicknesses_m.size(); ++t) {
    bool titled = false;
    for (const RevRun& r : s.runs) {
      if (r.thickness_m != s.job.thicknesses_m[t] || !r.ok) continue;
      const fs::path csv = s.job.run_dir / "curves" / fmt::format("T{:g}mm_seed{}.csv", 1e3 * r.thickness_m, r.packing_seed);
      plot += fmt::format("{}{} every ::1 using {}:{} with lines lt {} lw 1.5 {}", first ? "" : ", ", gnuplot_quote(csv.string()),
                          x, y, t + 1,
                          titled ? "notitle" : "title " + gnuplot_quote(fmt::format("T = {:g} mm", 1e3 * r.thickness_m)));
      first = false;
      titled = true;
    }
  }
  return plot + "\n";
}

// Per thickness from profiles/T<mm>mm.csv: column `mean` with `mean + 1` its seed standard
// deviation, as error bars, against sigma_z in kPa.
std::string profile_plot(const RevStudy& s, std::size_t mean, double scale) {
  std::string plot = "plot ";
  for (std::size_t t = 0; t < s.job.thicknesses_m.size(); ++t) {
    const double mm = 1e3 * s.job.thicknesses_m[t];
    const fs::path csv = s.job.run_dir / "profiles" / fmt::format("T{:g}mm.csv", mm);
    plot += fmt::format("{}{} every ::1 using ($1/1000):(${}*{}):(${}*{}) with yerrorlines lt {} lw 1.5 pt 7 ps 0.6 title {}",
                        t ? ", " : "", gnuplot_quote(csv.string()), mean, scale, mean + 1, scale, t + 1,
                        gnuplot_quote(fmt::format("T = {:g} mm", mm)));
  }
  return plot + "\n";
}

}  // namespace

std::vector<fs::path> plot_rev_study(const RevStudy& s) {
  const fs::path dir = s.job.run_dir;
  std::vector<fs::path> made;
  const auto draw = [&](const std::string& stem, const std::string& script) { draw_gnuplot_png(dir, stem, script, made); };
  const std::string title = fmt::format("{}: ", s.job.name);

  draw("rev_sigma_z", header(dir / "rev_sigma_z.png", "900,650") +
                          fmt::format("set title {}\nset xlabel 'volumetric strain (%)'\nset ylabel 'sigma_z (kPa)'\nset key "
                                      "top left\n",
                                      gnuplot_quote(title + "vertical pressure, loading and unloading")) +
                          curve_plot(s, "(100*$2)", "($3/1000)"));
  // profiles/T<mm>mm.csv: sigma_z, runs, k_x mean, sd, k_y mean, sd, step modulus mean, sd.
  std::string ratio = header(dir / "rev_pressure_ratio.png", "1200,500") +
                      "set multiplot layout 1,2\nset xlabel 'sigma_z (kPa)'\nset key top right\nset yrange [0:*]\n";
  ratio += fmt::format("set title {}\nset ylabel 'k_x'\n", gnuplot_quote(title + "k_x along loading (seed mean, sd)")) +
           profile_plot(s, 3, 1);
  ratio += fmt::format("set title {}\nset ylabel 'k_y'\n", gnuplot_quote(title + "k_y along loading (seed mean, sd)")) +
           profile_plot(s, 5, 1) + "unset multiplot\n";
  draw("rev_pressure_ratio", ratio);
  draw("rev_step_modulus",
       header(dir / "rev_step_modulus.png", "900,650") +
           fmt::format("set title {}\nset xlabel 'sigma_z (kPa)'\nset ylabel 'per-step modulus E (MPa)'\nset key top left\n",
                       gnuplot_quote(title + "per-step modulus along loading (seed mean, sd)")) +
           profile_plot(s, 7, 1e-6));

  // rev_table.csv: thickness_m, runs, then mean, sd, p, equivalence p of each quantity.
  const fs::path table = dir / "rev_table.csv";
  std::string q = header(dir / "rev_quantities.png", "1100,800") +
                  fmt::format("set multiplot layout 2,2 title {}\nset xlabel 'thickness T (mm)'\nset offsets graph 0.05, graph "
                              "0.05, graph 0.1, graph 0.1\nunset key\n",
                              gnuplot_quote(title + "against the thickness, error bars: seed standard deviation"));
  for (std::size_t k = 0; k < s.decision.quantities.size(); ++k) {
    const RevQuantity& quantity = s.decision.quantities[k];
    const std::size_t col = 3 + 4 * k;
    const std::string label = quantity.unit.empty() ? quantity.label : fmt::format("{} ({})", quantity.label, quantity.unit);
    q += fmt::format("set title {}\nset ylabel {}\n", gnuplot_quote(label), gnuplot_quote(label));
    q += fmt::format("plot {0} every ::1 using (1000*$1):(${1}*{3}):(${2}*{3}) with yerrorlines lw 1.5 pt 7\n",
                     gnuplot_quote(table.string()), col, col + 1, quantity.display_scale);
  }
  draw("rev_quantities", q + "unset multiplot\n");
  return made;
}

}  // namespace graincal
