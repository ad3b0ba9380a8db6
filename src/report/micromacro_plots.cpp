#include "report/micromacro_plots.hpp"

#include <fmt/format.h>

#include "report/plot.hpp"

namespace graincal {
namespace fs = std::filesystem;

std::vector<fs::path> plot_micromacro_study(const MicroMacroStudy& s) {
  const fs::path dir = s.job.run_dir, table = dir / "micromacro_table.csv";
  std::vector<fs::path> made;
  // micromacro_table.csv: 1 k_n, 2 k_t/k_n, 3 ok, ..., 8 nu, 9 E r/2k_n, 10 Voigt's, 11 best
  // fit's, 12 Voigt nu, 13 best-fit nu. Rows of one k_n: the others and failed ones are 1/0.
  const auto plot = [&](int simulated, int voigt, int best_fit) {
    std::string out = "plot ";
    for (std::size_t k = 0; k < s.job.normal_stiffnesses_n_per_m.size(); ++k) {
      const double kn = s.job.normal_stiffnesses_n_per_m[k];
      const std::string pick = fmt::format("(($1=={:.17g} && $3==1) ? ${{}} : 1/0)", kn);
      const std::string csv = gnuplot_quote(table.string());
      out += fmt::format("{}{} every ::1 using 2:{} with linespoints lt {} lw 2 pt 7 title {}, ", k ? ", " : "", csv,
                         fmt::format(fmt::runtime(pick), simulated), k + 1, gnuplot_quote(fmt::format("DEM, k_n = {:g} N/m", kn)));
      out += fmt::format("{} every ::1 using 2:{} with lines lt {} lw 1.5 dt 2 title {}, ", csv,
                         fmt::format(fmt::runtime(pick), voigt), k + 1, gnuplot_quote(fmt::format("Voigt, k_n = {:g}", kn)));
      out += fmt::format("{} every ::1 using 2:{} with lines lt {} lw 1.5 dt 3 title {}", csv,
                         fmt::format(fmt::runtime(pick), best_fit), k + 1, gnuplot_quote(fmt::format("best fit, k_n = {:g}", kn)));
    }
    return out + "\n";
  };
  const std::string title = fmt::format("{}: triaxial test at {:g} kPa, {} grains", s.job.name,
                                        1e-3 * s.job.base.protocol.confining_pressure_pa, s.job.base.specimen.particle_count);
  const auto draw = [&](const std::string& stem, const std::string& ylabel, const std::string& key, int simulated, int voigt,
                        int best_fit) {
    draw_gnuplot_png(dir, stem,
                     gnuplot_csv_png_header(dir / (stem + ".png"), "900,650") +
                         fmt::format("set title {}\nset xlabel 'k_t / k_n'\nset ylabel {}\nset key {}\n", gnuplot_quote(title),
                                     gnuplot_quote(ylabel), key) +
                         plot(simulated, voigt, best_fit),
                     made);
  };
  draw("micromacro_modulus", "E r / (2 k_n)", "top left", 9, 10, 11);
  draw("micromacro_poisson", "Poisson ratio nu", "top right", 8, 12, 13);
  return made;
}

}  // namespace graincal
